#include "core/grid2d.h"

#include <algorithm>
#include <stdexcept>

#include "core/slice_analysis.h"

namespace qscope {

std::vector<CartPoleState> GridStarts(const GridSpec& spec) {
  if (spec.x_var == spec.y_var) throw std::invalid_argument("GridStarts: x_var == y_var");
  if (spec.nx < 1 || spec.ny < 1) throw std::invalid_argument("GridStarts: empty grid");
  const auto xs = Linspace(spec.x_lo, spec.x_hi, spec.nx);
  const auto ys = Linspace(spec.y_lo, spec.y_hi, spec.ny);
  std::vector<CartPoleState> starts(static_cast<size_t>(spec.nx) * spec.ny, spec.fixed);
  for (int iy = 0; iy < spec.ny; ++iy) {
    for (int ix = 0; ix < spec.nx; ++ix) {
      CartPoleState& s = starts[static_cast<size_t>(iy) * spec.nx + ix];
      StateComponent(s, spec.x_var) = xs[ix];
      StateComponent(s, spec.y_var) = ys[iy];
    }
  }
  return starts;
}

namespace {
// every k-th of n indices with the last one included
std::vector<int> Subsample(int n, int target) {
  std::vector<int> idx;
  const int k = std::max(1, (n + std::max(target, 1) - 1) / std::max(target, 1));
  for (int i = 0; i < n; i += k) idx.push_back(i);
  if (idx.back() != n - 1) idx.push_back(n - 1);
  return idx;
}
}  // namespace

std::vector<int> CoarseGridIndices(const GridSpec& spec, int nx_coarse, int ny_coarse) {
  const auto cx = Subsample(spec.nx, nx_coarse);
  const auto cy = Subsample(spec.ny, ny_coarse);
  std::vector<int> out;
  out.reserve(cx.size() * cy.size());
  for (int iy : cy) {
    for (int ix : cx) out.push_back(iy * spec.nx + ix);
  }
  return out;
}

const char* GridQuantityName(GridQuantity q) {
  switch (q) {
    case GridQuantity::kQMax:
      return "max_a Q";
    case GridQuantity::kQLeft:
      return "Q(s, left)";
    case GridQuantity::kQRight:
      return "Q(s, right)";
    case GridQuantity::kGreedyAction:
      return "greedy action";
    case GridQuantity::kEpisodeLength:
      return "episode length";
  }
  return "?";
}

std::vector<float> GridValues(const QValues& q, GridQuantity quantity) {
  const size_t n = q.q_left.size();
  std::vector<float> v(n);
  for (size_t i = 0; i < n; ++i) {
    const uint8_t a = GreedyOf(q.q_left[i], q.q_right[i]);
    double value = 0;
    switch (quantity) {
      case GridQuantity::kQMax:
        value = std::max(q.q_left[i], q.q_right[i]);
        break;
      case GridQuantity::kQLeft:
        value = q.q_left[i];
        break;
      case GridQuantity::kQRight:
        value = q.q_right[i];
        break;
      case GridQuantity::kGreedyAction:
        value = a;
        break;
      case GridQuantity::kEpisodeLength:
        value = a ? q.steps_right[i] : q.steps_left[i];
        break;
    }
    v[i] = static_cast<float>(value);
  }
  return v;
}

}  // namespace qscope
