// The fast batch path for 5-H-1 ReLU Q-networks on (x, x_dot, theta, theta_dot, action):
// one shared first layer for both actions (the action input only shifts the hidden
// pre-activation by w1[:, 4]), SIMD across states, no allocation. The learning core fits
// nets and exports them as QNetWeights; rollouts and greedy policies evaluate them here.
#pragma once

#include <cstdint>
#include <vector>

namespace qscope {

// Weights of a 5-H-1 ReLU net: q(s, a) = b2 + sum_j w2[j] * relu(w1[j,:] . (s, a) + b1[j]).
struct QNetWeights {
  static constexpr int kInputs = 5;  // x, x_dot, theta, theta_dot, action in {0, 1}
  int hidden = 0;                    // H, 64 in the paper
  std::vector<float> w1;             // H x 5, row-major: w1[j * 5 + i]
  std::vector<float> b1;             // H
  std::vector<float> w2;             // H
  float b2 = 0;

  // True when the array sizes agree with `hidden`.
  bool IsConsistent() const;
};

// Q-values of both actions for n float32 observations given as four arrays. Any n >= 0.
// Rounding differs from a plain matrix product only in summation order (and FMA use).
void EvaluateQBothActions(const QNetWeights& net, int n, const float* x, const float* x_dot,
                          const float* theta, const float* theta_dot, float* q_left,
                          float* q_right);

// Greedy actions of the net for n observations: 1 iff q(s, 1) > q(s, 0) (ties go to 0).
void GreedyActions(const QNetWeights& net, int n, const float* x, const float* x_dot,
                   const float* theta, const float* theta_dot, uint8_t* actions);

// The plain forward pass of one input, in straightforward loop order: the reference the
// fast path is tested against.
float EvaluateQPlain(const QNetWeights& net, const float input[5]);

}  // namespace qscope
