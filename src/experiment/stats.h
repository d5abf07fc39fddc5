// Statistics of the claims (README "The paper's claims"): seeded percentile-bootstrap
// intervals, quantiles, Spearman rank correlation with ties, and the pooled within-group
// Spearman correlation (iteration fixed effects). Every random draw comes from an explicit
// seed: the same call gives the same interval on any machine and thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace qscope::experiment {

// A point estimate with a two-sided interval.
struct Interval {
  double estimate = 0;
  double lo = 0, hi = 0;
  int resamples = 0;  // bootstrap resamples used (0: no interval, lo = hi = estimate)
};

// Linear-interpolation quantile (numpy's default, "linear"/type 7) of `values`, q in [0, 1].
// Throws std::invalid_argument on an empty input.
double Quantile(std::vector<double> values, double q);
double Mean(std::span<const double> values);
// Interquartile range Quantile(0.75) - Quantile(0.25).
double Iqr(const std::vector<double>& values);

// Average ranks (1-based; tied values share the mean of their ranks), as scipy's rankdata.
std::vector<double> AverageRanks(std::span<const double> values);
// Pearson correlation; 0 when either side has no variance.
double Pearson(std::span<const double> x, std::span<const double> y);
// Spearman's rho: Pearson of the average ranks (ties handled as scipy.stats.spearmanr).
double Spearman(std::span<const double> x, std::span<const double> y);
// Spearman with group fixed effects: x and y ranked within each group, each group's mean rank
// subtracted, and the Pearson correlation of the pooled centred ranks. Measures whether x and
// y move together inside groups (iterations), not whether groups differ.
double PooledSpearman(std::span<const double> x, std::span<const double> y,
                      std::span<const int> group);

// Percentile bootstrap of statistic(sample) for a sample of `n` items: each resample draws n
// indices with replacement (stratified: within each group of `group`, when given, so every
// resample keeps each group's size), from Rng(DeriveSeed(seed, {b})) for resample b.
// `statistic` receives the resampled indices. level: 0.95 gives the 2.5 % / 97.5 % quantiles.
Interval BootstrapInterval(int n, const std::function<double(std::span<const int>)>& statistic,
                           int resamples, uint64_t seed, double level = 0.95,
                           std::span<const int> group = {});

// statistic(a) - statistic(b) with a two-sample bootstrap interval: each resample redraws `a`
// from `a` and `b` from `b` (BootstrapInterval stratified, `a` first).
Interval BootstrapDifference(std::span<const double> a, std::span<const double> b,
                             const std::function<double(const std::vector<double>&)>& statistic,
                             int resamples, uint64_t seed, double level = 0.95);

// The mean of `values` with its bootstrap interval (resampling the values).
Interval BootstrapMean(std::span<const double> values, int resamples, uint64_t seed,
                       double level = 0.95);

}  // namespace qscope::experiment
