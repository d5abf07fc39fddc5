// The claims' statistics against values computed by scipy 1.10.1 / numpy 1.24.2 (Debian 12's
// python3-scipy, python3-numpy), with the Python that produced each constant beside it.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "core/rng.h"
#include "experiment/stats.h"

using namespace qscope::experiment;

namespace {
// x, y with ties on both sides
const std::vector<double> kX = {1, 2, 2, 3, 5, 8, 8, 8, 13, 21};
const std::vector<double> kY = {2, 1, 4, 4, 3, 9, 7, 10, 12, 11};
const std::vector<int> kGroup = {0, 0, 0, 0, 0, 1, 1, 1, 1, 1};
}  // namespace

TEST_CASE("quantiles match numpy's linear interpolation", "[experiment][stats]") {
  const std::vector<double> a = {3, 1, 4, 1, 5, 9, 2, 6, 5, 3, 5};
  // np.percentile(a, 25), 75, 2.5, 97.5
  CHECK(Quantile(a, 0.25) == 2.5);
  CHECK(Quantile(a, 0.75) == 5.0);
  CHECK(Quantile(a, 0.025) == Approx(1.0));
  CHECK(Quantile(a, 0.975) == Approx(8.25));
  CHECK(Iqr(a) == 2.5);
  CHECK_THROWS_AS(Quantile({}, 0.5), std::invalid_argument);
}

TEST_CASE("average ranks and Spearman with ties match scipy", "[experiment][stats]") {
  // scipy.stats.rankdata(kX)
  const std::vector<double> want = {1, 2.5, 2.5, 4, 5, 7, 7, 7, 9, 10};
  CHECK(AverageRanks(kX) == want);
  // scipy.stats.spearmanr(kX, kY).correlation
  CHECK(Spearman(kX, kY) == Approx(0.9043899119322806).epsilon(1e-12));
  CHECK(Spearman(kX, kX) == Approx(1.0));
  std::vector<double> reversed(kX.rbegin(), kX.rend());
  CHECK(Spearman(kX, reversed) < 0);
  CHECK(Spearman(kX, std::vector<double>(10, 1.0)) == 0);  // no variance: 0, not NaN
}

TEST_CASE("pooled Spearman removes group effects", "[experiment][stats]") {
  // numpy: per group r = rankdata(v[m]); c[m] = r - r.mean(); then
  // scipy.stats.pearsonr(cx, cy)[0] = 0.5819318591078242
  CHECK(PooledSpearman(kX, kY, kGroup) == Approx(0.5819318591078242).epsilon(1e-12));
  // two groups with opposite levels but the same order inside: +1 pooled, while a plain
  // Spearman over everything is dominated by the level difference
  const std::vector<double> x = {1, 2, 3, 4, 11, 12, 13, 14};
  const std::vector<double> y = {11, 12, 13, 14, 1, 2, 3, 4};
  const std::vector<int> g = {0, 0, 0, 0, 1, 1, 1, 1};
  CHECK(PooledSpearman(x, y, g) == Approx(1.0));
  CHECK(Spearman(x, y) < 0);
}

TEST_CASE("bootstrap intervals are seeded, cover the estimate and shrink with n",
          "[experiment][stats]") {
  qscope::Rng rng(5);
  std::vector<double> small(20), large(2000);
  for (double& v : small) v = rng.Uniform();
  for (double& v : large) v = rng.Uniform();
  const Interval a = BootstrapMean(small, 2000, 7);
  const Interval b = BootstrapMean(small, 2000, 7);
  const Interval c = BootstrapMean(small, 2000, 8);
  CHECK(a.lo == b.lo);
  CHECK(a.hi == b.hi);
  CHECK((a.lo != c.lo || a.hi != c.hi));
  CHECK(a.lo < a.estimate);
  CHECK(a.estimate < a.hi);
  // about the normal interval of the mean: 2 x 1.96 x (the sample's sd / sqrt(n))
  double m = 0, q = 0;
  for (double v : small) m += v / small.size();
  for (double v : small) q += (v - m) * (v - m) / small.size();
  CHECK(a.hi - a.lo == Approx(2 * 1.96 * std::sqrt(q / small.size())).epsilon(0.15));
  const Interval l = BootstrapMean(large, 1000, 7);
  CHECK(l.hi - l.lo < (a.hi - a.lo) / 5);
  CHECK(l.lo < 0.5);
  CHECK(l.hi > 0.5);
  // a constant sample has a zero-width interval
  const Interval k = BootstrapMean(std::vector<double>(10, 3.0), 100, 1);
  CHECK(k.lo == 3.0);
  CHECK(k.hi == 3.0);
}

TEST_CASE("stratified bootstrap keeps every group's size", "[experiment][stats]") {
  bool sizes_kept = true;
  BootstrapInterval(
      10,
      [&](std::span<const int> idx) {
        int in0 = 0;
        for (int i : idx) in0 += kGroup[i] == 0;
        if (in0 != 5) sizes_kept = false;
        return 0.0;
      },
      200, 3, 0.95, kGroup);
  CHECK(sizes_kept);
  CHECK_THROWS_AS(BootstrapInterval(
                      3, [](std::span<const int>) { return 0.0; }, 10, 1, 0.95, kGroup),
                  std::invalid_argument);
}

TEST_CASE("a two-sample bootstrap difference redraws each sample from itself",
          "[experiment][stats]") {
  const std::vector<double> a = {1, 2, 3, 4, 5, 6}, b = {0, 0, 1, 1};
  const auto mean = [](const std::vector<double>& v) { return Mean(v); };
  const Interval d = BootstrapDifference(a, b, mean, 2000, 42);
  CHECK(d.estimate == Approx(3.5 - 0.5));
  CHECK(d.lo < d.estimate);
  CHECK(d.hi > d.estimate);
  // the same as the stratified bootstrap of the pooled sample, `a` as stratum 0
  const std::vector<double> pooled = {1, 2, 3, 4, 5, 6, 0, 0, 1, 1};
  const std::vector<int> group = {0, 0, 0, 0, 0, 0, 1, 1, 1, 1};
  const Interval same = BootstrapInterval(
      10,
      [&](std::span<const int> idx) {
        double s[2] = {0, 0};
        int n[2] = {0, 0};
        for (int i : idx) s[group[i]] += pooled[i], ++n[group[i]];
        return s[0] / n[0] - s[1] / n[1];
      },
      2000, 42, 0.95, group);
  CHECK(d.lo == same.lo);
  CHECK(d.hi == same.hi);
  // a difference that is not there: identical samples give an interval around 0
  const Interval none = BootstrapDifference(a, a, mean, 2000, 7);
  CHECK(none.estimate == 0);
  CHECK(none.lo < 0);
  CHECK(none.hi > 0);
}
