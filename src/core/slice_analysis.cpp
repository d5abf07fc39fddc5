#include "core/slice_analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace qscope {

std::vector<SliceJump> FindLargestJumps(const std::vector<double>& xs,
                                        const std::vector<std::vector<double>>& curves, int count,
                                        int min_separation) {
  std::vector<SliceJump> all;
  for (size_t a = 0; a < curves.size(); ++a) {
    const auto& y = curves[a];
    if (y.size() != xs.size()) throw std::invalid_argument("FindLargestJumps: size mismatch");
    for (size_t i = 0; i + 1 < y.size(); ++i) {
      const double d = std::fabs(y[i + 1] - y[i]);
      if (!std::isfinite(d) || d <= 0) continue;  // flat pairs are no jumps
      all.push_back({static_cast<int>(i), static_cast<int>(a), xs[i], xs[i + 1], d});
    }
  }
  // largest first; equal sizes by position, so the order is deterministic
  std::sort(all.begin(), all.end(), [](const SliceJump& p, const SliceJump& q) {
    if (p.size != q.size) return p.size > q.size;
    if (p.index != q.index) return p.index < q.index;
    return p.action < q.action;
  });
  std::vector<SliceJump> picked;
  for (const auto& j : all) {
    if (static_cast<int>(picked.size()) >= count) break;
    bool near = false;
    for (const auto& p : picked) {
      if (std::abs(p.index - j.index) < min_separation) {
        near = true;
        break;
      }
    }
    if (!near) picked.push_back(j);
  }
  return picked;
}

std::vector<DisagreementRun> FindDisagreements(const std::vector<uint8_t>& a,
                                               const std::vector<uint8_t>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("FindDisagreements: size mismatch");
  std::vector<DisagreementRun> runs;
  const int n = static_cast<int>(a.size());
  int i = 0;
  while (i < n) {
    if (a[i] == b[i]) {
      ++i;
      continue;
    }
    int j = i + 1;
    while (j < n && a[j] != b[j]) ++j;
    runs.push_back({i, j});
    i = j;
  }
  return runs;
}

}  // namespace qscope
