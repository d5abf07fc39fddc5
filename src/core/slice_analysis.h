// Analysis of computed Q-slices: the largest jumps between neighbouring points (where the true
// Q-function is discontinuous) and the runs of points where two greedy choices disagree.
#pragma once

#include <cstdint>
#include <vector>

namespace qscope {

// A jump between points `index` and `index + 1` of a sampled curve.
struct SliceJump {
  int index = 0;   // left point of the pair
  int action = 0;  // which curve (0 = Q(s, left), 1 = Q(s, right))
  double x0 = 0, x1 = 0;
  double size = 0;  // |y[index + 1] - y[index]|
};

// The `count` largest |y[i+1] - y[i]| of the curves (one per action), largest first. A jump is
// skipped when a larger one already listed lies within `min_separation` points of it (either
// curve), so one discontinuity is listed once. Non-finite values and flat pairs are skipped.
std::vector<SliceJump> FindLargestJumps(const std::vector<double>& xs,
                                        const std::vector<std::vector<double>>& curves, int count,
                                        int min_separation = 2);

// Greedy action of a pair of Q-values: 1 iff q_right > q_left (ties to 0, as GreedyNetPolicy).
inline uint8_t GreedyOf(double q_left, double q_right) { return q_right > q_left ? 1 : 0; }

// A run of consecutive points [begin, end) on which two action sequences disagree.
struct DisagreementRun {
  int begin = 0, end = 0;
};

// Runs where a[i] != b[i] (same length).
std::vector<DisagreementRun> FindDisagreements(const std::vector<uint8_t>& a,
                                               const std::vector<uint8_t>& b);

}  // namespace qscope
