// Policy evaluation as in the paper: 1,000 start states from CartPole's reset distribution,
// up to 5,000 steps each (no 500-step limit), undiscounted sum of the paper's reward.
#pragma once

#include <cstdint>
#include <vector>

#include "core/cartpole.h"
#include "core/policy.h"
#include "core/rng.h"
#include "core/rollout.h"

namespace qscope {

// Threads, trig, cancel and progress come from RolloutControl (rollout.h); the horizon is
// max_steps and returns are undiscounted.
struct EvaluationOptions : RolloutControl {
  int num_episodes = 1000;  // start states drawn from the reset distribution
  int max_steps = 5000;     // episode length cap; reaching it counts as balanced
  uint64_t seed = 0;        // start state i comes from stream DeriveSeed(seed, {0, i})
};

struct EvaluationSummary {
  int num_episodes = 0;
  int max_steps = 0;
  double mean_return = 0;  // mean undiscounted return over episodes
  double std_return = 0;   // population standard deviation over episodes
  double min_return = 0;
  double max_return = 0;
  double mean_length = 0;    // mean steps per episode
  double fraction_full = 0;  // share of episodes that reach max_steps without terminating
  bool successful = false;   // every episode reaches max_steps
};

// One state of CartPole's reset distribution U[-0.05, 0.05]^4: x, x_dot, theta, theta_dot drawn
// from `rng` in that order (Gymnasium's reset; the data set's episodes start so as well).
CartPoleState DrawResetState(Rng& rng);

// `n` start states from U[-0.05, 0.05]^4, state i from its own stream (see EvaluationOptions).
std::vector<CartPoleState> SampleResetStates(int n, uint64_t seed);

// Evaluates the policy; per-episode outcomes go to `episodes` when it is not null.
EvaluationSummary EvaluatePolicy(const Policy& policy, const EvaluationOptions& options,
                                 std::vector<RolloutOutcome>* episodes = nullptr);

}  // namespace qscope
