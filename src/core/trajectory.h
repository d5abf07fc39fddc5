// One recorded episode from a chosen start and first action under a policy: every state,
// action and reward, for the explorer's cart-pole player. The same arithmetic as the batched
// rollouts (rollout.h), so the recorded discounted return equals the true Q-value shown.
#pragma once

#include <cstdint>
#include <vector>

#include "core/cartpole.h"
#include "core/policy.h"

namespace qscope {

struct TrajectoryOptions {
  int max_steps = 1000;    // transitions at most (K for a Q-value, 5,000 for an evaluation)
  double gamma = 0.99;     // discount of the k-th reward is gamma^k (std::pow), as rollouts
  uint64_t lane_seed = 0;  // stochastic policies draw from Rng(lane_seed) (a rollout lane's
                           // stream is DeriveSeed(seed, {lane}))
};

struct Trajectory {
  std::vector<CartPoleState> states;  // states[0] = start, states[k + 1] after step k
  std::vector<uint8_t> actions;       // actions[k] taken in states[k]
  std::vector<double> rewards;        // rewards[k] earned arriving in states[k + 1]
  std::vector<double> discounted;     // discounted[k]: return after k + 1 steps, discounted
  std::vector<double> undiscounted;   // undiscounted[k]: the same without discount
  bool terminated = false;            // the last state is terminal
  int steps() const { return static_cast<int>(actions.size()); }
};

// Runs from `start`: action `first_action` (0/1, or -1 = the policy's) first, then the policy.
Trajectory RecordTrajectory(const Policy& policy, const CartPoleState& start, int first_action,
                            const TrajectoryOptions& options);

}  // namespace qscope
