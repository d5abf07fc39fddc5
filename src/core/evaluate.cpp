#include "core/evaluate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/rng.h"

namespace qscope {

CartPoleState DrawResetState(Rng& rng) {
  CartPoleState s;
  s.x = rng.Uniform(-kResetHalfWidth, kResetHalfWidth);
  s.x_dot = rng.Uniform(-kResetHalfWidth, kResetHalfWidth);
  s.theta = rng.Uniform(-kResetHalfWidth, kResetHalfWidth);
  s.theta_dot = rng.Uniform(-kResetHalfWidth, kResetHalfWidth);
  return s;
}

std::vector<CartPoleState> SampleResetStates(int n, uint64_t seed) {
  std::vector<CartPoleState> states(n);
  for (int i = 0; i < n; ++i) {
    Rng rng(DeriveSeed(seed, {0, static_cast<uint64_t>(i)}));
    states[i] = DrawResetState(rng);
  }
  return states;
}

EvaluationSummary EvaluatePolicy(const Policy& policy, const EvaluationOptions& options,
                                 std::vector<RolloutOutcome>* episodes) {
  if (options.num_episodes <= 0) throw std::invalid_argument("EvaluatePolicy: no episodes");
  if (options.max_steps <= 0) throw std::invalid_argument("EvaluatePolicy: max_steps <= 0");
  const auto starts = SampleResetStates(options.num_episodes, options.seed);
  std::vector<RolloutLane> lanes(starts.size());
  for (size_t i = 0; i < starts.size(); ++i) lanes[i] = {starts[i], -1};
  const RolloutOptions ro{{options, /*horizon=*/options.max_steps, /*gamma=*/1.0},
                          DeriveSeed(options.seed, {1})};
  std::vector<RolloutOutcome> local;
  std::vector<RolloutOutcome>& out = episodes ? *episodes : local;
  RunRollouts(policy, lanes, ro, &out);

  EvaluationSummary s;
  s.num_episodes = options.num_episodes;
  s.max_steps = options.max_steps;
  double sum = 0, sum_len = 0;
  int full = 0;
  s.min_return = out[0].undiscounted_return;
  s.max_return = out[0].undiscounted_return;
  for (const auto& o : out) {
    sum += o.undiscounted_return;
    sum_len += o.steps;
    if (!o.terminated && o.steps == options.max_steps) ++full;
    s.min_return = std::min(s.min_return, o.undiscounted_return);
    s.max_return = std::max(s.max_return, o.undiscounted_return);
  }
  const double n = static_cast<double>(out.size());
  s.mean_return = sum / n;
  double var = 0;
  for (const auto& o : out)
    var += (o.undiscounted_return - s.mean_return) * (o.undiscounted_return - s.mean_return);
  s.std_return = std::sqrt(var / n);
  s.mean_length = sum_len / n;
  s.fraction_full = full / n;
  s.successful = full == options.num_episodes;
  return s;
}

}  // namespace qscope
