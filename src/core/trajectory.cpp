#include "core/trajectory.h"

#include <cmath>
#include <stdexcept>

#include "core/cartpole_step.h"

namespace qscope {

Trajectory RecordTrajectory(const Policy& policy, const CartPoleState& start, int first_action,
                            const TrajectoryOptions& options) {
  if (options.max_steps < 0) throw std::invalid_argument("RecordTrajectory: max_steps < 0");
  Trajectory t;
  t.states.push_back(start);
  Rng rng(options.lane_seed);
  const bool stochastic = policy.IsStochastic();
  CartPoleState s = start;
  double disc = 0, undisc = 0;
  for (int k = 0; k < options.max_steps; ++k) {
    uint8_t action = 0;
    if (k == 0 && first_action >= 0) {
      // a fixed first action takes no policy call and no random draw (as RunRollouts)
      action = static_cast<uint8_t>(first_action);
    } else {
      const Observation o = ToObservation(s);
      policy.Act({&o.x, &o.x_dot, &o.theta, &o.theta_dot, 1}, &action, stochastic ? &rng : nullptr);
    }
    s = Step(s, action);
    // the rollouts' reward form and summation order, so the returns match them bit for bit
    const double r = PaperReward(s.x, s.theta);
    disc = disc + std::pow(options.gamma, k) * r;
    undisc = undisc + r;
    t.actions.push_back(action);
    t.states.push_back(s);
    t.rewards.push_back(r);
    t.discounted.push_back(disc);
    t.undiscounted.push_back(undisc);
    if (IsTerminal(s)) {
      t.terminated = true;
      break;
    }
  }
  return t;
}

}  // namespace qscope
