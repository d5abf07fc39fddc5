// Two-variable sweeps of the state space: a regular grid over two state variables (the other
// two held), and the maps the explorer's heat-map shows over it (true Q, greedy action of the
// true Q, episode length), computed from the Q-values of the grid's starts (slice.h).
#pragma once

#include <vector>

#include "core/cartpole.h"
#include "core/slice.h"

namespace qscope {

struct GridSpec {
  StateVariable x_var = StateVariable::kTheta;     // varies along a row
  StateVariable y_var = StateVariable::kThetaDot;  // varies between rows
  double x_lo = -kThetaThreshold, x_hi = kThetaThreshold;
  double y_lo = -3.5, y_hi = 3.5;
  int nx = 64, ny = 64;  // cells per axis (>= 1)
  CartPoleState fixed;   // the two held variables (the swept ones are ignored)
};

// nx * ny starts, row-major: start (ix, iy) at index iy * nx + ix, x from Linspace(x_lo, x_hi,
// nx), y from Linspace(y_lo, y_hi, ny) (row 0 at y_lo). Throws when x_var == y_var.
std::vector<CartPoleState> GridStarts(const GridSpec& spec);

// Indices of a sub-grid with about `nx_coarse` x `ny_coarse` cells (every k-th row and column,
// the last row/column included), for a coarse first pass.
std::vector<int> CoarseGridIndices(const GridSpec& spec, int nx_coarse, int ny_coarse);

enum class GridQuantity {
  kQMax,           // max_a Q(s, a): the state value under the policy after the better action
  kQLeft,          // Q(s, left)
  kQRight,         // Q(s, right)
  kGreedyAction,   // argmax_a Q(s, a): 0 left, 1 right (ties to 0)
  kEpisodeLength,  // steps of the rollout that starts with the better action (<= horizon)
};

const char* GridQuantityName(GridQuantity q);

// The map of `quantity` from Q-values computed on the grid's starts (q.q_left.size() = nx*ny).
std::vector<float> GridValues(const QValues& q, GridQuantity quantity);

}  // namespace qscope
