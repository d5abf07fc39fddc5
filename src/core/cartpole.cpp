#include "core/cartpole.h"

#include <cmath>
#include <cstring>

#include "core/cartpole_step.h"
#include "core/reward.h"

namespace qscope {

const char* StateVariableName(StateVariable v) {
  switch (v) {
    case StateVariable::kX:
      return "x";
    case StateVariable::kXDot:
      return "x_dot";
    case StateVariable::kTheta:
      return "theta";
    case StateVariable::kThetaDot:
      return "theta_dot";
  }
  return "?";
}

bool ParseStateVariable(const char* name, StateVariable* out) {
  static const char* const kNames[] = {"x", "x_dot", "theta", "theta_dot"};
  for (int i = 0; i < 4; ++i) {
    if (std::strcmp(name, kNames[i]) == 0) {
      *out = static_cast<StateVariable>(i);
      return true;
    }
  }
  return false;
}

double& StateComponent(CartPoleState& s, StateVariable v) {
  switch (v) {
    case StateVariable::kX:
      return s.x;
    case StateVariable::kXDot:
      return s.x_dot;
    case StateVariable::kTheta:
      return s.theta;
    case StateVariable::kThetaDot:
      break;
  }
  return s.theta_dot;
}

double StateComponent(const CartPoleState& s, StateVariable v) {
  return StateComponent(const_cast<CartPoleState&>(s), v);
}

double Reward(const CartPoleState& next) {
  // volatile keeps GCC from folding pow(v, 2.0) into v*v, which is what must not happen here
  static volatile double two = 2.0;
  const double e = two;
  return (1 - std::pow(next.x / 2.4, e) + 1 - std::pow(next.theta / 0.2095, e)) / 2;
}

void StepBatchWithTrig(int n, double* __restrict x, double* __restrict x_dot,
                       double* __restrict theta, double* __restrict theta_dot,
                       const uint8_t* __restrict action, const double* __restrict sin_theta,
                       const double* __restrict cos_theta) {
  for (int i = 0; i < n; ++i) {
    StepWithTrig(x[i], x_dot[i], theta[i], theta_dot[i], action[i], sin_theta[i], cos_theta[i]);
  }
}

int AccumulateRewards(int n, const double* __restrict x, const double* __restrict x_dot,
                      const double* __restrict theta, const double* __restrict theta_dot,
                      double discount, double* __restrict discounted,
                      double* __restrict undiscounted, uint8_t* __restrict terminal) {
  int num_terminal = 0;
  for (int i = 0; i < n; ++i) {
    const double r = PaperReward(x[i], theta[i]);
    discounted[i] = discounted[i] + discount * r;
    undiscounted[i] = undiscounted[i] + r;
    const double sum = x[i] + x_dot[i] + theta[i] + theta_dot[i];
    const uint8_t not_finite = static_cast<uint8_t>(!std::isfinite(sum));
    terminal[i] = IsTerminalMask(x[i], theta[i]) | not_finite;
    num_terminal += terminal[i];
  }
  return num_terminal;
}

CartPoleState Step(const CartPoleState& s, int action) {
  CartPoleState n = s;
  StepInPlace(n.x, n.x_dot, n.theta, n.theta_dot, action);
  return n;
}

}  // namespace qscope
