// Small helpers of the hand-timed explorer benchmarks (bench_explorer, bench_click).
#pragma once

#include <algorithm>
#include <chrono>
#include <vector>

namespace qscope::bench {

using Clock = std::chrono::steady_clock;

inline double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

inline double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace qscope::bench
