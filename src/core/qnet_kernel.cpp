#include "core/qnet_kernel.h"

#include <algorithm>

namespace qscope {
namespace {

// States per tile: the inner loops run over a tile and vectorise across states.
constexpr int kTile = 32;

// Evaluates one tile of exactly `kTile` states (callers pad the tail).
inline void EvaluateTile(const QNetWeights& net, const float* __restrict x,
                         const float* __restrict x_dot, const float* __restrict theta,
                         const float* __restrict theta_dot, float* __restrict q_left,
                         float* __restrict q_right) {
  alignas(64) float acc0[kTile];
  alignas(64) float acc1[kTile];
  for (int t = 0; t < kTile; ++t) acc0[t] = acc1[t] = net.b2;
  const float* w1 = net.w1.data();
  for (int j = 0; j < net.hidden; ++j) {
    const float w_x = w1[j * 5 + 0], w_xd = w1[j * 5 + 1], w_th = w1[j * 5 + 2],
                w_thd = w1[j * 5 + 3], w_a = w1[j * 5 + 4];
    const float b = net.b1[j], v = net.w2[j];
    for (int t = 0; t < kTile; ++t) {
      const float h = w_x * x[t] + w_xd * x_dot[t] + w_th * theta[t] + w_thd * theta_dot[t] + b;
      acc0[t] += v * std::max(h, 0.0f);
      acc1[t] += v * std::max(h + w_a, 0.0f);
    }
  }
  for (int t = 0; t < kTile; ++t) {
    q_left[t] = acc0[t];
    q_right[t] = acc1[t];
  }
}

}  // namespace

bool QNetWeights::IsConsistent() const {
  return hidden > 0 && w1.size() == static_cast<size_t>(hidden) * kInputs &&
         b1.size() == static_cast<size_t>(hidden) && w2.size() == static_cast<size_t>(hidden);
}

void EvaluateQBothActions(const QNetWeights& net, int n, const float* x, const float* x_dot,
                          const float* theta, const float* theta_dot, float* q_left,
                          float* q_right) {
  int i = 0;
  for (; i + kTile <= n; i += kTile) {
    EvaluateTile(net, x + i, x_dot + i, theta + i, theta_dot + i, q_left + i, q_right + i);
  }
  if (i < n) {
    // pad the tail with zeros; each lane is computed independently, so padding cannot
    // change the real lanes' values
    alignas(64) float px[kTile] = {}, pxd[kTile] = {}, pth[kTile] = {}, pthd[kTile] = {};
    alignas(64) float q0[kTile], q1[kTile];
    const int m = n - i;
    std::copy(x + i, x + n, px);
    std::copy(x_dot + i, x_dot + n, pxd);
    std::copy(theta + i, theta + n, pth);
    std::copy(theta_dot + i, theta_dot + n, pthd);
    EvaluateTile(net, px, pxd, pth, pthd, q0, q1);
    std::copy(q0, q0 + m, q_left + i);
    std::copy(q1, q1 + m, q_right + i);
  }
}

void GreedyActions(const QNetWeights& net, int n, const float* x, const float* x_dot,
                   const float* theta, const float* theta_dot, uint8_t* actions) {
  alignas(64) float q0[kTile], q1[kTile];
  for (int i = 0; i < n; i += kTile) {
    const int m = std::min(kTile, n - i);
    EvaluateQBothActions(net, m, x + i, x_dot + i, theta + i, theta_dot + i, q0, q1);
    for (int t = 0; t < m; ++t) actions[i + t] = q1[t] > q0[t] ? 1 : 0;
  }
}

float EvaluateQPlain(const QNetWeights& net, const float input[5]) {
  float out = net.b2;
  for (int j = 0; j < net.hidden; ++j) {
    float h = net.b1[j];
    for (int i = 0; i < 5; ++i) h += net.w1[j * 5 + i] * input[i];
    out += net.w2[j] * std::max(h, 0.0f);
  }
  return out;
}

}  // namespace qscope
