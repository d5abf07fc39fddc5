// CartPole-v1 against Gymnasium's own output, to the last bit.
#include <catch2/catch.hpp>
#include <cstring>
#include <limits>
#include <vector>

#include "core/cartpole.h"
#include "core/cartpole_step.h"
#include "core/evaluate.h"
#include "core/reward.h"
#include "support/csv.h"

using qscope::CartPoleState;
using qscope::test::Csv;
using qscope::test::ReadCsv;
using qscope::test::ReferencePath;

namespace {

CartPoleState StateAt(const Csv& csv, size_t row, const std::string& prefix) {
  return {csv.At(row, prefix + "x"), csv.At(row, prefix + "x_dot"), csv.At(row, prefix + "theta"),
          csv.At(row, prefix + "theta_dot")};
}

// Bitwise equality, so -0.0 vs 0.0 or a last-bit difference fails.
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool SameState(const CartPoleState& a, const CartPoleState& b) {
  return SameBits(a.x, b.x) && SameBits(a.x_dot, b.x_dot) && SameBits(a.theta, b.theta) &&
         SameBits(a.theta_dot, b.theta_dot);
}

}  // namespace

TEST_CASE("single steps match Gymnasium bit for bit", "[core][cartpole]") {
  const Csv csv = ReadCsv(ReferencePath("cartpole_steps.csv"));
  REQUIRE(csv.rows.size() == 2000);
  int mismatched_states = 0, mismatched_flags = 0, mismatched_rewards = 0;
  for (size_t i = 0; i < csv.rows.size(); ++i) {
    const CartPoleState s = StateAt(csv, i, "");
    const int action = static_cast<int>(csv.At(i, "action"));
    const CartPoleState next = qscope::Step(s, action);
    if (!SameState(next, StateAt(csv, i, "next_"))) ++mismatched_states;
    if (qscope::IsTerminal(next) != (csv.At(i, "terminated") == 1)) ++mismatched_flags;
    if (!SameBits(qscope::Reward(next), csv.At(i, "reward"))) ++mismatched_rewards;
  }
  CHECK(mismatched_states == 0);
  CHECK(mismatched_flags == 0);
  CHECK(mismatched_rewards == 0);
}

TEST_CASE("random-policy episodes match Gymnasium when chained", "[core][cartpole]") {
  const Csv csv = ReadCsv(ReferencePath("cartpole_episodes.csv"));
  REQUIRE(!csv.rows.empty());
  int episodes = 0, mismatches = 0;
  CartPoleState s;
  double last_episode = -1;
  for (size_t i = 0; i < csv.rows.size(); ++i) {
    if (csv.At(i, "episode") != last_episode) {
      // only the first state of each episode comes from the file; the rest is our own chain
      s = StateAt(csv, i, "");
      last_episode = csv.At(i, "episode");
      ++episodes;
      // Gymnasium's reset distribution
      CHECK(std::abs(s.x) <= qscope::kResetHalfWidth);
      CHECK(std::abs(s.theta_dot) <= qscope::kResetHalfWidth);
    }
    s = qscope::Step(s, static_cast<int>(csv.At(i, "action")));
    if (!SameState(s, StateAt(csv, i, "next_"))) ++mismatches;
    if (qscope::IsTerminal(s) != (csv.At(i, "terminated") == 1)) ++mismatches;
    if (!SameBits(qscope::Reward(s), csv.At(i, "reward"))) ++mismatches;
  }
  CHECK(episodes == 50);
  CHECK(mismatches == 0);
}

TEST_CASE("termination box uses strict inequalities at Gymnasium's thresholds",
          "[core][cartpole]") {
  CHECK(qscope::kThetaThreshold == 12 * 2 * 3.141592653589793 / 360);
  CHECK_FALSE(qscope::IsTerminal(2.4, 0.0));
  CHECK(qscope::IsTerminal(std::nextafter(2.4, 3.0), 0.0));
  CHECK_FALSE(qscope::IsTerminal(0.0, -qscope::kThetaThreshold));
  CHECK(qscope::IsTerminal(0.0, std::nextafter(-qscope::kThetaThreshold, -1.0)));
}

TEST_CASE("the reward is the paper's formula with the literal 0.2095", "[core][reward]") {
  CHECK(qscope::Reward({0, 0, 0, 0}) == 1.0);
  CHECK(qscope::Reward({2.4, 0, 0, 0}) == Approx(0.5));
  CHECK(qscope::Reward({0, 0, 0.2095, 0}) == Approx(0.5));
  CHECK(qscope::Reward({0, 5, 0, -3}) == 1.0);  // velocities do not matter
}

TEST_CASE("the hot-path reward is within 2 ulp of 1.0 of the reference reward", "[core][reward]") {
  const Csv csv = ReadCsv(ReferencePath("cartpole_steps.csv"));
  int differ = 0;
  for (size_t i = 0; i < csv.rows.size(); ++i) {
    const double exact = csv.At(i, "reward");
    const double fast = qscope::PaperReward(csv.At(i, "next_x"), csv.At(i, "next_theta"));
    REQUIRE(std::abs(fast - exact) <= 2 * std::numeric_limits<double>::epsilon());
    differ += fast != exact;
  }
  CHECK(differ < 10);
}

TEST_CASE("reset states are uniform in [-0.05, 0.05] and seeded", "[core][cartpole]") {
  const auto a = qscope::SampleResetStates(5000, 7);
  const auto b = qscope::SampleResetStates(5000, 7);
  const auto c = qscope::SampleResetStates(5000, 8);
  double mean = 0, lo = 1, hi = -1;
  for (size_t i = 0; i < a.size(); ++i) {
    REQUIRE(SameState(a[i], b[i]));
    for (double v : {a[i].x, a[i].x_dot, a[i].theta, a[i].theta_dot}) {
      REQUIRE(v >= -0.05);
      REQUIRE(v < 0.05);
      mean += v;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  mean /= 4.0 * a.size();
  CHECK(std::abs(mean) < 0.002);
  CHECK(lo < -0.0499);
  CHECK(hi > 0.0499);
  CHECK_FALSE(SameState(a[0], c[0]));
  // a prefix does not depend on how many states are drawn
  const auto prefix = qscope::SampleResetStates(10, 7);
  for (size_t i = 0; i < prefix.size(); ++i) CHECK(SameState(prefix[i], a[i]));
}

TEST_CASE("sincos returns the bits of sin and cos", "[core][cartpole]") {
  // the hot loops call sincos; Gymnasium calls np.sin and np.cos (libm's sin and cos)
  int mismatches = 0;
  for (int i = 0; i <= 400000; ++i) {
    for (double scale : {0.25, 4.0, 100.0}) {
      volatile double theta = scale * (i / 200000.0 - 1.0);
      double s, c;
      qscope::SinCos(theta, &s, &c);
      const double s_ref = std::sin(theta), c_ref = std::cos(theta);
      mismatches += !SameBits(s, s_ref) || !SameBits(c, c_ref);
    }
  }
  CHECK(mismatches == 0);
}

TEST_CASE("the batched step equals the scalar step bit for bit", "[core][cartpole]") {
  const Csv csv = ReadCsv(ReferencePath("cartpole_steps.csv"));
  const int n = static_cast<int>(csv.rows.size());
  std::vector<double> x(n), xd(n), th(n), thd(n), sn(n), cs(n);
  std::vector<uint8_t> a(n);
  for (int i = 0; i < n; ++i) {
    const CartPoleState s = StateAt(csv, i, "");
    x[i] = s.x, xd[i] = s.x_dot, th[i] = s.theta, thd[i] = s.theta_dot;
    a[i] = static_cast<uint8_t>(csv.At(i, "action"));
  }
  qscope::StepBatch(n, x.data(), xd.data(), th.data(), thd.data(), a.data(), sn.data(), cs.data());
  int mismatches = 0;
  for (int i = 0; i < n; ++i) {
    mismatches += !SameState({x[i], xd[i], th[i], thd[i]}, StateAt(csv, i, "next_"));
  }
  CHECK(mismatches == 0);
}
