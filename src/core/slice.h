// True Q-values along slices of the state space: sweep one state variable, hold the others,
// roll out both first actions under a policy. Epsilon-greedy (stochastic) policies average M
// seeded samples per start and report the standard error of that mean.
#pragma once

#include <cstdint>
#include <vector>

#include "core/cartpole.h"
#include "core/policy.h"
#include "core/rollout.h"

namespace qscope {

// numpy.linspace(lo, hi, n): lo + i * ((hi - lo) / (n - 1)), last point exactly hi.
std::vector<double> Linspace(double lo, double hi, int n);

// Horizon K, gamma, threads, trig, cancel and progress come from RolloutSettings (rollout.h).
struct QValueOptions : RolloutSettings {
  int samples = 1;    // M rollouts per (start, action) for stochastic policies
  uint64_t seed = 0;  // lane (start, action, sample) draws from DeriveSeed(seed, {lane})
};

// Per start state: Q for first action 0 (left) and 1 (right), their standard errors (zero for
// deterministic policies), and mean episode lengths of the rollouts.
struct QValues {
  std::vector<double> q_left, q_right;
  std::vector<double> sem_left, sem_right;
  std::vector<double> steps_left, steps_right;
  int samples = 1;
  int64_t total_steps = 0;  // transitions simulated
  bool complete = true;     // false when cancelled
};

// Q^pi_K(s, a) for every start and both first actions.
QValues ComputeQValues(const Policy& policy, const std::vector<CartPoleState>& starts,
                       const QValueOptions& options);

// A one-variable sweep: `points` values of `sweep` from lo to hi, the rest as in `fixed`.
struct SliceSpec {
  StateVariable sweep = StateVariable::kTheta;
  double lo = -kThetaThreshold;
  double hi = kThetaThreshold;
  int points = 10000;
  CartPoleState fixed;  // values of the three held variables (the swept one is ignored)
};

// The default sweep range for a variable: +-threshold for x and theta, +-3 / +-3.5 for the
// velocities (the ranges of the reference data).
void DefaultSweepRange(StateVariable v, double* lo, double* hi);

std::vector<CartPoleState> SliceStarts(const SliceSpec& spec);

}  // namespace qscope
