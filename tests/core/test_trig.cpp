// The SIMD sin/cos path against the exact one it approximates.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "core/policy.h"
#include "core/slice.h"
#include "core/trig.h"

using namespace qscope;

TEST_CASE("trig modes parse and name themselves", "[core][trig]") {
  TrigMode m;
  REQUIRE(ParseTrigMode("exact", &m));
  CHECK(m == TrigMode::kExact);
  REQUIRE(ParseTrigMode("simd", &m));
  CHECK(m == TrigMode::kSimd);
  CHECK_FALSE(ParseTrigMode("fast", &m));
  CHECK(std::string(TrigModeName(TrigMode::kSimd)) == "simd");
}

TEST_CASE("exact batch trig is libm's sin and cos", "[core][trig]") {
  const int n = 1001;
  std::vector<double> th(n), s(n), c(n);
  for (int i = 0; i < n; ++i) th[i] = -0.3 + 0.6 * i / (n - 1);
  SinCosBatch(TrigMode::kExact, n, th.data(), s.data(), c.data());
  for (int i = 0; i < n; ++i) {
    REQUIRE(s[i] == std::sin(th[i]));
    REQUIRE(c[i] == std::cos(th[i]));
  }
}

TEST_CASE("SIMD trig is within 1 ulp of libm", "[core][trig]") {
  if (!HasSimdTrig()) {
    WARN("built without SLEEF: the SIMD path falls back to the exact one");
  }
  const int n = 100003;  // not a multiple of the vector width
  std::vector<double> th(n), s(n), c(n);
  for (int i = 0; i < n; ++i) th[i] = -0.5 + 1.0 * i / (n - 1);
  SinCosBatch(TrigMode::kSimd, n, th.data(), s.data(), c.data());
  int differ = 0;
  for (int i = 0; i < n; ++i) {
    const double es = std::sin(th[i]), ec = std::cos(th[i]);
    REQUIRE(std::abs(s[i] - es) <= std::abs(std::nextafter(es, 2.0) - es) * 1.0001);
    REQUIRE(std::abs(c[i] - ec) <= std::abs(std::nextafter(ec, 2.0) - ec) * 1.0001);
    differ += s[i] != es || c[i] != ec;
  }
  if (HasSimdTrig()) CHECK(differ > 0);  // it really is another implementation
}

TEST_CASE("SIMD rollouts agree with exact ones except near discontinuities", "[core][trig]") {
  SliceSpec spec;
  spec.points = 2001;
  const auto starts = SliceStarts(spec);
  QValueOptions exact_opt, simd_opt;
  simd_opt.trig = TrigMode::kSimd;
  // short horizons: last-bit differences cannot grow into a different trajectory yet
  exact_opt.horizon = simd_opt.horizon = 20;
  AntiAnglePolicy policy;
  auto e = ComputeQValues(policy, starts, exact_opt);
  auto s = ComputeQValues(policy, starts, simd_opt);
  for (size_t i = 0; i < starts.size(); ++i) REQUIRE(std::abs(e.q_left[i] - s.q_left[i]) < 1e-10);
  // the full horizon: most points agree closely; a few may fall on the other side of a jump
  exact_opt.horizon = simd_opt.horizon = 1000;
  e = ComputeQValues(policy, starts, exact_opt);
  s = ComputeQValues(policy, starts, simd_opt);
  int close = 0;
  for (size_t i = 0; i < starts.size(); ++i) {
    close +=
        std::abs(e.q_left[i] - s.q_left[i]) < 1e-6 && std::abs(e.q_right[i] - s.q_right[i]) < 1e-6;
  }
  CHECK(close >= 0.95 * starts.size());
}
