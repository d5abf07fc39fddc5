// Batched K-step rollouts: the hot path behind true Q-values, policy evaluation and the
// BSF-NFQ-real-dyn targets. Multithreaded and deterministic: each lane's outcome depends only
// on its start, first action, the policy and its own random stream DeriveSeed(seed, {lane}).
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "core/cartpole.h"
#include "core/policy.h"
#include "core/trig.h"

namespace qscope {

// One rollout to run: from `start`, first action fixed (0/1) or chosen by the policy (-1).
struct RolloutLane {
  CartPoleState start;
  int first_action = -1;
};

struct RolloutOptions {
  int horizon = 1000;                // K: at most this many transitions per lane
  double gamma = 0.99;               // discount of the k-th reward is gamma^k (std::pow)
  uint64_t seed = 0;                 // stochastic policies: lane i draws from DeriveSeed(seed, {i})
  int num_threads = 0;               // 0 = all hardware threads
  TrigMode trig = TrigMode::kExact;  // kSimd: SLEEF sin/cos (faster, not bit-exact)
  // Optional: set to true from another thread to stop early (outcomes are then partial).
  const std::atomic<bool>* cancel = nullptr;
  // Optional: incremented by the number of lanes finished, for progress displays.
  std::atomic<int64_t>* lanes_done = nullptr;
};

// What one lane earned. The transition into a terminal state earns its reward and ends it.
struct RolloutOutcome {
  double discounted_return = 0;    // sum_k gamma^k r(s_{k+1})
  double undiscounted_return = 0;  // sum_k r(s_{k+1})
  int32_t steps = 0;               // transitions taken, <= horizon
  bool terminated = false;         // arrived in a terminal state within the horizon
};

// Runs every lane; outcomes[i] belongs to lanes[i]. Returns false if cancelled.
bool RunRollouts(const Policy& policy, const std::vector<RolloutLane>& lanes,
                 const RolloutOptions& options, std::vector<RolloutOutcome>* outcomes);

// Total transitions simulated by a set of outcomes (the unit of the throughput figures).
int64_t CountSteps(const std::vector<RolloutOutcome>& outcomes);

}  // namespace qscope
