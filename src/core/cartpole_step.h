// The inline CartPole step used by the hot loops (rollout, evaluation, data set). Kept in one
// place so every caller performs exactly Gymnasium's sequence of float64 operations.
#pragma once

#include <math.h>

#include <cmath>
#include <cstdint>

#include "core/cartpole.h"

namespace qscope {

// Advances (x, x_dot, theta, theta_dot) in place by one step of the given action, given
// sintheta = sin(theta) and costheta = cos(theta). Branch-free so batch loops vectorise.
inline void StepWithTrig(double& x, double& x_dot, double& theta, double& theta_dot, int action,
                         double sintheta, double costheta) {
  const double force = action == 1 ? kForceMag : -kForceMag;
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

// sin and cos of theta in one libm call. glibc's sincos shares its code paths with sin and
// cos and returns the same bits (tests/core/test_cartpole.cpp), at about two thirds of their
// combined cost.
inline void SinCos(double theta, double* sintheta, double* costheta) {
  ::sincos(theta, sintheta, costheta);
}

// One step, exactly Gymnasium's sequence of float64 operations.
inline void StepInPlace(double& x, double& x_dot, double& theta, double& theta_dot, int action) {
  double sintheta, costheta;
  SinCos(theta, &sintheta, &costheta);
  StepWithTrig(x, x_dot, theta, theta_dot, action, sintheta, costheta);
}

// The paper's reward r(s') on the arrived-in state, squares as products: the hot-path form.
// 0.2095 is the paper's literal, not the termination threshold. Python's `v**2` calls libm's
// pow, which for about 1 input in 2,000 rounds differently from v*v (1 ulp); Reward() in
// reward.h reproduces that bit for bit, this form is within 2 ulp (of 1.0) of it.
inline double PaperReward(double x, double theta) {
  return (1 - (x / 2.4) * (x / 2.4) + 1 - (theta / 0.2095) * (theta / 0.2095)) / 2;
}

// Steps n states (structure of arrays) in place given their sin/cos: the arithmetic of
// StepWithTrig vectorised across states (defined out of line so the restrict qualifiers
// survive; GCC 12 drops them when an inline callee is inlined and then does not vectorise).
void StepBatchWithTrig(int n, double* __restrict x, double* __restrict x_dot,
                       double* __restrict theta, double* __restrict theta_dot,
                       const uint8_t* __restrict action, const double* __restrict sin_theta,
                       const double* __restrict cos_theta);

// Steps n states in place: libm's sin/cos first, then StepBatchWithTrig. `sin_buf` and
// `cos_buf` hold n doubles of scratch.
inline void StepBatch(int n, double* x, double* x_dot, double* theta, double* theta_dot,
                      const uint8_t* action, double* sin_buf, double* cos_buf) {
  for (int i = 0; i < n; ++i) SinCos(theta[i], &sin_buf[i], &cos_buf[i]);
  StepBatchWithTrig(n, x, x_dot, theta, theta_dot, action, sin_buf, cos_buf);
}

// For n arrived-in states: adds r and discount * r to the returns, marks the states that end
// a rollout (1) in `terminal`, and returns how many there are. A state ends it when it is
// terminal (IsTerminal) or not finite (x + x_dot + theta + theta_dot is NaN or infinite: a
// learned model can diverge). Vectorised like StepBatchWithTrig.
int AccumulateRewards(int n, const double* __restrict x, const double* __restrict x_dot,
                      const double* __restrict theta, const double* __restrict theta_dot,
                      double discount, double* __restrict discounted,
                      double* __restrict undiscounted, uint8_t* __restrict terminal);

}  // namespace qscope
