#include "experiment/stats.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>

#include "core/rng.h"

namespace qscope::experiment {

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) throw std::invalid_argument("Quantile: no values");
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (pos - i) * (v[i + 1] - v[i]);
}

double Mean(std::span<const double> v) {
  double s = 0;
  for (double a : v) s += a;
  return v.empty() ? 0 : s / v.size();
}

double Iqr(const std::vector<double>& v) { return Quantile(v, 0.75) - Quantile(v, 0.25); }

std::vector<double> AverageRanks(std::span<const double> v) {
  std::vector<int> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return v[a] < v[b]; });
  std::vector<double> rank(v.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double r = 0.5 * (i + j) + 1;  // mean of the 1-based ranks i+1 .. j+1
    for (size_t k = i; k <= j; ++k) rank[order[k]] = r;
    i = j + 1;
  }
  return rank;
}

double Pearson(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size()) throw std::invalid_argument("Pearson: sizes differ");
  const double mx = Mean(x), my = Mean(y);
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0;
}

double Spearman(std::span<const double> x, std::span<const double> y) {
  const auto rx = AverageRanks(x), ry = AverageRanks(y);
  return Pearson(rx, ry);
}

double PooledSpearman(std::span<const double> x, std::span<const double> y,
                      std::span<const int> group) {
  if (x.size() != y.size() || x.size() != group.size())
    throw std::invalid_argument("PooledSpearman: sizes differ");
  std::map<int, std::vector<size_t>> members;
  for (size_t i = 0; i < group.size(); ++i) members[group[i]].push_back(i);
  std::vector<double> cx(x.size()), cy(y.size());
  for (const auto& [g, idx] : members) {
    std::vector<double> gx, gy;
    for (size_t i : idx) gx.push_back(x[i]), gy.push_back(y[i]);
    const auto rx = AverageRanks(gx), ry = AverageRanks(gy);
    const double mx = Mean(rx), my = Mean(ry);
    for (size_t k = 0; k < idx.size(); ++k) cx[idx[k]] = rx[k] - mx, cy[idx[k]] = ry[k] - my;
  }
  double sxy = 0, sxx = 0, syy = 0;  // the centred ranks have mean 0 already
  for (size_t i = 0; i < cx.size(); ++i) {
    sxy += cx[i] * cy[i];
    sxx += cx[i] * cx[i];
    syy += cy[i] * cy[i];
  }
  return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0;
}

Interval BootstrapInterval(int n, const std::function<double(std::span<const int>)>& statistic,
                           int resamples, uint64_t seed, double level, std::span<const int> group) {
  if (n < 1) throw std::invalid_argument("BootstrapInterval: empty sample");
  if (!group.empty() && static_cast<int>(group.size()) != n)
    throw std::invalid_argument("BootstrapInterval: one group per item needed");
  if (!(level > 0 && level < 1)) throw std::invalid_argument("BootstrapInterval: level in (0, 1)");
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  Interval out;
  out.estimate = statistic(all);
  if (resamples < 1) {
    out.lo = out.hi = out.estimate;
    return out;
  }
  // strata in a fixed order (by group id), each keeping its size
  std::map<int, std::vector<int>> strata;
  for (int i = 0; i < n; ++i) strata[group.empty() ? 0 : group[i]].push_back(i);
  std::vector<double> stats(resamples);
  std::vector<int> pick(n);
  for (int b = 0; b < resamples; ++b) {
    Rng rng(DeriveSeed(seed, {static_cast<uint64_t>(b)}));
    int w = 0;
    for (const auto& [g, idx] : strata) {
      for (size_t k = 0; k < idx.size(); ++k)
        pick[w++] = idx[rng.Below(static_cast<uint32_t>(idx.size()))];
    }
    stats[b] = statistic(pick);
  }
  out.lo = Quantile(stats, (1 - level) / 2);
  out.hi = Quantile(stats, 1 - (1 - level) / 2);
  out.resamples = resamples;
  return out;
}

Interval BootstrapDifference(std::span<const double> a, std::span<const double> b,
                             const std::function<double(const std::vector<double>&)>& statistic,
                             int resamples, uint64_t seed, double level) {
  std::vector<double> values(a.begin(), a.end());
  values.insert(values.end(), b.begin(), b.end());
  std::vector<int> group(a.size(), 0);
  group.resize(values.size(), 1);
  return BootstrapInterval(
      static_cast<int>(values.size()),
      [&](std::span<const int> idx) {
        std::vector<double> first, second;
        for (int k : idx) (group[k] == 0 ? first : second).push_back(values[k]);
        return statistic(first) - statistic(second);
      },
      resamples, seed, level, group);
}

Interval BootstrapMean(std::span<const double> values, int resamples, uint64_t seed, double level) {
  return BootstrapInterval(
      static_cast<int>(values.size()),
      [&](std::span<const int> idx) {
        double s = 0;
        for (int i : idx) s += values[i];
        return s / idx.size();
      },
      resamples, seed, level);
}

}  // namespace qscope::experiment
