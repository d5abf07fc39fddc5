// The inline CartPole step used by the hot loops (rollout, evaluation, data set). Kept in one
// place so every caller performs exactly Gymnasium's sequence of float64 operations.
#pragma once

#include <cmath>

#include "core/cartpole.h"

namespace qscope {

// Advances (x, x_dot, theta, theta_dot) in place by one step of the given action.
inline void StepInPlace(double& x, double& x_dot, double& theta, double& theta_dot, int action) {
  const double force = action == 1 ? kForceMag : -kForceMag;
  const double costheta = std::cos(theta);
  const double sintheta = std::sin(theta);
  const double temp = (force + kPoleMassLength * (theta_dot * theta_dot) * sintheta) / kTotalMass;
  const double thetaacc =
      (kGravity * sintheta - costheta * temp) /
      (kPoleHalfLength * (4.0 / 3.0 - kMassPole * (costheta * costheta) / kTotalMass));
  const double xacc = temp - kPoleMassLength * thetaacc * costheta / kTotalMass;
  // positions move with the old velocities (Gymnasium's "euler" integrator)
  x = x + kTau * x_dot;
  x_dot = x_dot + kTau * xacc;
  theta = theta + kTau * theta_dot;
  theta_dot = theta_dot + kTau * thetaacc;
}

// The paper's reward r(s') on the arrived-in state, squares as products: the hot-path form.
// 0.2095 is the paper's literal, not the termination threshold. Python's `v**2` calls libm's
// pow, which for about 1 input in 2,000 rounds differently from v*v (1 ulp); Reward() in
// reward.h reproduces that bit for bit, this form is within 2 ulp (of 1.0) of it.
inline double PaperReward(double x, double theta) {
  return (1 - (x / 2.4) * (x / 2.4) + 1 - (theta / 0.2095) * (theta / 0.2095)) / 2;
}

}  // namespace qscope
