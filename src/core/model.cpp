#include "core/model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/cartpole_step.h"
#include "core/parallel.h"
#include "core/rng.h"

namespace qscope {
namespace {

constexpr int kBlockLanes = 512;  // lanes per parallel task, as in rollout.cpp
constexpr int kTile = 32;         // lanes per kernel call; loops vectorise across a tile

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

struct ModelBlock {
  std::vector<double> x, x_dot, theta, theta_dot, discounted, undiscounted;
  std::vector<float> ox, ox_dot, otheta, otheta_dot;
  std::vector<int32_t> lane;
  std::vector<uint8_t> action;
  std::vector<Rng> rng;
  explicit ModelBlock(int n)
      : x(n),
        x_dot(n),
        theta(n),
        theta_dot(n),
        discounted(n),
        undiscounted(n),
        ox(n),
        ox_dot(n),
        otheta(n),
        otheta_dot(n),
        lane(n),
        action(n),
        rng(n) {}
};

void RunModelBlock(const TransitionModel& model, const Policy& policy,
                   const std::vector<RolloutLane>& lanes, int begin, int end,
                   const RolloutOptions& options, const std::vector<double>& discount,
                   ModelBlock& b, std::vector<RolloutOutcome>& outcomes) {
  const bool stochastic = policy.IsStochastic();
  int n = end - begin;
  for (int i = 0; i < n; ++i) {
    const RolloutLane& l = lanes[begin + i];
    b.x[i] = l.start.x;
    b.x_dot[i] = l.start.x_dot;
    b.theta[i] = l.start.theta;
    b.theta_dot[i] = l.start.theta_dot;
    b.discounted[i] = 0;
    b.undiscounted[i] = 0;
    b.lane[i] = begin + i;
    if (stochastic) b.rng[i].Seed(DeriveSeed(options.seed, {static_cast<uint64_t>(begin + i)}));
  }
  for (int k = 0; k < options.horizon && n > 0; ++k) {
    for (int i = 0; i < n; ++i) {
      b.ox[i] = static_cast<float>(b.x[i]);
      b.ox_dot[i] = static_cast<float>(b.x_dot[i]);
      b.otheta[i] = static_cast<float>(b.theta[i]);
      b.otheta_dot[i] = static_cast<float>(b.theta_dot[i]);
    }
    // the policy sees every lane (one call per step, so stochastic lanes draw in lane order);
    // fixed first actions then override its choice at k = 0. A stochastic policy's draws at
    // k = 0 therefore differ from RunRollouts', which skips fixed lanes; deterministic
    // policies give identical actions.
    policy.Act({b.ox.data(), b.ox_dot.data(), b.otheta.data(), b.otheta_dot.data(), n},
               b.action.data(), stochastic ? b.rng.data() : nullptr);
    if (k == 0) {
      for (int i = 0; i < n; ++i) {
        const int fixed = lanes[b.lane[i]].first_action;
        if (fixed >= 0) b.action[i] = static_cast<uint8_t>(fixed);
      }
    }
    for (int i = 0; i < n; i += kTile) {
      ModelStepTile(model, std::min(kTile, n - i), &b.x[i], &b.x_dot[i], &b.theta[i],
                    &b.theta_dot[i], &b.action[i]);
    }
    const double d = discount[k];
    int w = 0;
    for (int i = 0; i < n; ++i) {
      const double r = PaperReward(b.x[i], b.theta[i]);
      const double disc = b.discounted[i] + d * r;
      const double undisc = b.undiscounted[i] + r;
      if (IsTerminal(b.x[i], b.theta[i]) ||
          !std::isfinite(b.x[i] + b.x_dot[i] + b.theta[i] + b.theta_dot[i])) {
        RolloutOutcome& o = outcomes[b.lane[i]];
        o.discounted_return = disc;
        o.undiscounted_return = undisc;
        o.steps = k + 1;
        o.terminated = true;
        continue;
      }
      b.x[w] = b.x[i];
      b.x_dot[w] = b.x_dot[i];
      b.theta[w] = b.theta[i];
      b.theta_dot[w] = b.theta_dot[i];
      b.discounted[w] = disc;
      b.undiscounted[w] = undisc;
      b.lane[w] = b.lane[i];
      if (stochastic) b.rng[w] = b.rng[i];
      ++w;
    }
    n = w;
  }
  for (int i = 0; i < n; ++i) {
    RolloutOutcome& o = outcomes[b.lane[i]];
    o.discounted_return = b.discounted[i];
    o.undiscounted_return = b.undiscounted[i];
    o.steps = options.horizon;
    o.terminated = false;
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

bool RunModelRollouts(const TransitionModel& model, const Policy& policy,
                      const std::vector<RolloutLane>& lanes, const RolloutOptions& options,
                      std::vector<RolloutOutcome>* outcomes) {
  if (options.horizon <= 0)
    throw std::invalid_argument("RunModelRollouts: horizon must be positive");
  if (!(options.gamma > 0 && options.gamma <= 1)) {
    throw std::invalid_argument("RunModelRollouts: gamma must be in (0, 1]");
  }
  if (!model.IsConsistent()) throw std::invalid_argument("RunModelRollouts: inconsistent model");
  outcomes->assign(lanes.size(), RolloutOutcome{});
  std::vector<double> discount(options.horizon);
  for (int k = 0; k < options.horizon; ++k) discount[k] = std::pow(options.gamma, k);
  const int num_lanes = static_cast<int>(lanes.size());
  const int num_blocks = (num_lanes + kBlockLanes - 1) / kBlockLanes;
  std::atomic<bool> cancelled{false};
  const int threads = std::min(ResolveThreadCount(options.num_threads), std::max(num_blocks, 1));
  ParallelFor(num_blocks, threads, [&](int block) {
    if (options.cancel && options.cancel->load(std::memory_order_relaxed)) {
      cancelled.store(true);
      return;
    }
    thread_local ModelBlock state(kBlockLanes);
    const int begin = block * kBlockLanes;
    const int end = std::min(num_lanes, begin + kBlockLanes);
    RunModelBlock(model, policy, lanes, begin, end, options, discount, state, *outcomes);
    if (options.lanes_done) options.lanes_done->fetch_add(end - begin);
  });
  return !cancelled.load();
}

}  // namespace qscope
