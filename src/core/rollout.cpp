#include "core/rollout.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/cartpole_step.h"
#include "core/parallel.h"

namespace qscope {
namespace {

// Lanes per task: enough to keep the SIMD policy kernels busy, few enough to balance 2 cores.
constexpr int kBlockLanes = 512;

// Structure-of-arrays state of one block's still-running lanes, compacted every step.
struct BlockState {
  std::vector<double> x, x_dot, theta, theta_dot, discounted, undiscounted;
  std::vector<float> ox, ox_dot, otheta, otheta_dot;
  std::vector<int32_t> lane;  // index into the job's lanes
  std::vector<uint8_t> action, terminal;
  std::vector<double> sin_theta, cos_theta;
  std::vector<Rng> rng;
  // gather buffers for the first step, where only some lanes ask the policy
  std::vector<float> gx, gx_dot, gtheta, gtheta_dot;
  std::vector<uint8_t> gaction;
  std::vector<Rng> grng;
  std::vector<int32_t> gindex;

  explicit BlockState(int n)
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
        terminal(n),
        sin_theta(n),
        cos_theta(n),
        rng(n),
        gx(n),
        gx_dot(n),
        gtheta(n),
        gtheta_dot(n),
        gaction(n),
        grng(n),
        gindex(n) {}
};

void RunBlock(const Policy& policy, const std::vector<RolloutLane>& lanes, int begin, int end,
              const RolloutOptions& options, const std::vector<double>& discount, BlockState& b,
              std::vector<RolloutOutcome>& outcomes) {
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
    if (k == 0) {
      // fixed first actions take no policy call (and no random draws); the rest are gathered
      int m = 0;
      for (int i = 0; i < n; ++i) {
        const int fixed = lanes[b.lane[i]].first_action;
        if (fixed >= 0) {
          b.action[i] = static_cast<uint8_t>(fixed);
        } else {
          b.gindex[m] = i;
          b.gx[m] = b.ox[i];
          b.gx_dot[m] = b.ox_dot[i];
          b.gtheta[m] = b.otheta[i];
          b.gtheta_dot[m] = b.otheta_dot[i];
          if (stochastic) b.grng[m] = b.rng[i];
          ++m;
        }
      }
      if (m > 0) {
        policy.Act({b.gx.data(), b.gx_dot.data(), b.gtheta.data(), b.gtheta_dot.data(), m},
                   b.gaction.data(), stochastic ? b.grng.data() : nullptr);
        for (int g = 0; g < m; ++g) {
          b.action[b.gindex[g]] = b.gaction[g];
          if (stochastic) b.rng[b.gindex[g]] = b.grng[g];
        }
      }
    } else {
      policy.Act({b.ox.data(), b.ox_dot.data(), b.otheta.data(), b.otheta_dot.data(), n},
                 b.action.data(), stochastic ? b.rng.data() : nullptr);
    }
    const double d = discount[k];
    // libm trig first, then the branch-free arithmetic vectorised across lanes
    SinCosBatch(options.trig, n, b.theta.data(), b.sin_theta.data(), b.cos_theta.data());
    StepBatchWithTrig(n, b.x.data(), b.x_dot.data(), b.theta.data(), b.theta_dot.data(),
                      b.action.data(), b.sin_theta.data(), b.cos_theta.data());
    const int num_terminal =
        AccumulateRewards(n, b.x.data(), b.theta.data(), d, b.discounted.data(),
                          b.undiscounted.data(), b.terminal.data());
    if (num_terminal == 0) continue;
    int w = 0;
    for (int i = 0; i < n; ++i) {
      if (b.terminal[i]) {
        RolloutOutcome& o = outcomes[b.lane[i]];
        o.discounted_return = b.discounted[i];
        o.undiscounted_return = b.undiscounted[i];
        o.steps = k + 1;
        o.terminated = true;
        continue;
      }
      b.x[w] = b.x[i];
      b.x_dot[w] = b.x_dot[i];
      b.theta[w] = b.theta[i];
      b.theta_dot[w] = b.theta_dot[i];
      b.discounted[w] = b.discounted[i];
      b.undiscounted[w] = b.undiscounted[i];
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

}  // namespace

bool RunRollouts(const Policy& policy, const std::vector<RolloutLane>& lanes,
                 const RolloutOptions& options, std::vector<RolloutOutcome>* outcomes) {
  if (options.horizon <= 0) throw std::invalid_argument("RunRollouts: horizon must be positive");
  if (!(options.gamma > 0 && options.gamma <= 1)) {
    throw std::invalid_argument("RunRollouts: gamma must be in (0, 1]");
  }
  outcomes->assign(lanes.size(), RolloutOutcome{});
  std::vector<double> discount(options.horizon);
  for (int k = 0; k < options.horizon; ++k) discount[k] = std::pow(options.gamma, k);
  const int num_lanes = static_cast<int>(lanes.size());
  const int num_blocks = (num_lanes + kBlockLanes - 1) / kBlockLanes;
  std::atomic<bool> cancelled{false};
  const int threads = std::min(ResolveThreadCount(options.num_threads), std::max(num_blocks, 1));
  // one reusable block state per worker thread, keyed by a thread-local slot
  ParallelFor(num_blocks, threads, [&](int block) {
    if (options.cancel && options.cancel->load(std::memory_order_relaxed)) {
      cancelled.store(true);
      return;
    }
    thread_local BlockState state(kBlockLanes);
    const int begin = block * kBlockLanes;
    const int end = std::min(num_lanes, begin + kBlockLanes);
    RunBlock(policy, lanes, begin, end, options, discount, state, *outcomes);
    if (options.lanes_done) options.lanes_done->fetch_add(end - begin);
  });
  return !cancelled.load();
}

int64_t CountSteps(const std::vector<RolloutOutcome>& outcomes) {
  int64_t total = 0;
  for (const auto& o : outcomes) total += o.steps;
  return total;
}

}  // namespace qscope
