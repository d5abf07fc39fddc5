#include "core/model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/rng.h"

namespace qscope {
namespace {

constexpr int kTile = 32;  // lanes per kernel call; loops vectorise across a tile

// Standardised inputs of m <= kTile lanes into u[5][kTile] (zero-padded).
inline void StandardiseTile(const TransitionModel& model, int m, const double* x,
                            const double* x_dot, const double* theta, const double* theta_dot,
                            const uint8_t* action, float u[5][kTile]) {
  const double* cols[4] = {x, x_dot, theta, theta_dot};
  for (int i = 0; i < 4; ++i) {
    for (int t = 0; t < kTile; ++t) {
      u[i][t] = t < m
                    ? static_cast<float>((cols[i][t] - model.input_mean[i]) / model.input_scale[i])
                    : 0.0f;
    }
  }
  for (int t = 0; t < kTile; ++t) {
    u[4][t] =
        t < m ? static_cast<float>((action[t] - model.input_mean[4]) / model.input_scale[4]) : 0.0f;
  }
}

// out[t] = net(u[:, t]) for a full tile: the plain loop order of EvaluateQPlain per lane, so
// each lane's value does not depend on its neighbours.
inline void NetTile(const QNetWeights& net, const float u[5][kTile], float* __restrict out) {
  for (int t = 0; t < kTile; ++t) out[t] = 0.0f;
  for (int j = 0; j < net.hidden; ++j) {
    const float* w = &net.w1[j * 5];
    const float b = net.b1[j], v = net.w2[j];
    for (int t = 0; t < kTile; ++t) {
      float h = b;
      h += w[0] * u[0][t];
      h += w[1] * u[1][t];
      h += w[2] * u[2][t];
      h += w[3] * u[3][t];
      h += w[4] * u[4][t];
      out[t] += v * std::max(h, 0.0f);
    }
  }
  for (int t = 0; t < kTile; ++t) out[t] += net.b2;
}

// Advances m <= kTile lanes in place by one model step.
inline void ModelStepTile(const TransitionModel& model, int m, double* x, double* x_dot,
                          double* theta, double* theta_dot, const uint8_t* action) {
  alignas(64) float u[5][kTile];
  alignas(64) float out[kTile];
  StandardiseTile(model, m, x, x_dot, theta, theta_dot, action, u);
  double* cols[4] = {x, x_dot, theta, theta_dot};
  for (int k = 0; k < 4; ++k) {
    NetTile(model.delta_nets[k], u, out);
    for (int t = 0; t < m; ++t) cols[k][t] += model.delta_mean[k] + model.delta_scale[k] * out[t];
  }
}

void MeanAndScale(const std::vector<double>& v, double* mean, double* scale) {
  double s = 0;
  for (double a : v) s += a;
  *mean = s / v.size();
  double q = 0;
  for (double a : v) q += (a - *mean) * (a - *mean);
  const double sd = std::sqrt(q / v.size());
  *scale = sd > 0 ? sd : 1.0;
}

}  // namespace

bool TransitionModel::IsConsistent() const {
  for (const auto& n : delta_nets) {
    if (!n.IsConsistent()) return false;
  }
  for (double s : input_scale) {
    if (!(s > 0) || !std::isfinite(s)) return false;
  }
  for (double s : delta_scale) {
    if (!(s > 0) || !std::isfinite(s)) return false;
  }
  return true;
}

TransitionModel FitTransitionModel(const TransitionDataset& d, const FitOptions& fit, uint64_t seed,
                                   std::vector<FitResult>* fits) {
  const int n = static_cast<int>(d.size());
  if (n < 2) throw std::invalid_argument("FitTransitionModel: need at least 2 transitions");
  TransitionModel model;
  std::vector<std::vector<double>> in(5, std::vector<double>(n)), delta(4, std::vector<double>(n));
  for (int r = 0; r < n; ++r) {
    const CartPoleState& s = d.state[r];
    const CartPoleState& t = d.next_state[r];
    in[0][r] = s.x;
    in[1][r] = s.x_dot;
    in[2][r] = s.theta;
    in[3][r] = s.theta_dot;
    in[4][r] = d.action[r];
    delta[0][r] = t.x - s.x;
    delta[1][r] = t.x_dot - s.x_dot;
    delta[2][r] = t.theta - s.theta;
    delta[3][r] = t.theta_dot - s.theta_dot;
  }
  for (int i = 0; i < 5; ++i) MeanAndScale(in[i], &model.input_mean[i], &model.input_scale[i]);
  for (int k = 0; k < 4; ++k) MeanAndScale(delta[k], &model.delta_mean[k], &model.delta_scale[k]);
  Eigen::MatrixXf x(5, n);
  for (int r = 0; r < n; ++r) {
    for (int i = 0; i < 5; ++i)
      x(i, r) = static_cast<float>((in[i][r] - model.input_mean[i]) / model.input_scale[i]);
  }
  if (fits) fits->clear();
  for (int k = 0; k < 4; ++k) {
    Eigen::RowVectorXf y(n);
    for (int r = 0; r < n; ++r)
      y[r] = static_cast<float>((delta[k][r] - model.delta_mean[k]) / model.delta_scale[k]);
    FitOptions o = fit;
    o.seed = DeriveSeed(seed, {static_cast<uint64_t>(k)});
    FitResult result = FitMlp(x, y, o);
    model.delta_nets[k] = result.net.ToQNetWeights();
    if (fits) fits->push_back(std::move(result));
  }
  return model;
}

CartPoleState PredictNextState(const TransitionModel& model, const CartPoleState& s, int action) {
  double x = s.x, x_dot = s.x_dot, theta = s.theta, theta_dot = s.theta_dot;
  const uint8_t a = static_cast<uint8_t>(action);
  ModelStepTile(model, 1, &x, &x_dot, &theta, &theta_dot, &a);
  return {x, x_dot, theta, theta_dot};
}

ModelDynamics::ModelDynamics(TransitionModel model) : model_(std::move(model)) {
  if (!model_.IsConsistent()) throw std::invalid_argument("ModelDynamics: inconsistent model");
}

void ModelDynamics::Step(const StateBatch& s, const uint8_t* actions) const {
  for (int i = 0; i < s.size; i += kTile) {
    ModelStepTile(model_, std::min(kTile, s.size - i), &s.x[i], &s.x_dot[i], &s.theta[i],
                  &s.theta_dot[i], &actions[i]);
  }
}

}  // namespace qscope
