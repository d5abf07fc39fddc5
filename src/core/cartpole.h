// CartPole-v1 exactly as Gymnasium defines it (classic_control/cartpole.py), float64 state.
// Operation order follows Gymnasium's source so results match it to the last bit when built
// with -ffp-contract=off and std::sin/std::cos.
#pragma once

#include <array>
#include <cstdint>

namespace qscope {

constexpr double kGravity = 9.8;   // m/s^2
constexpr double kMassCart = 1.0;  // kg
constexpr double kMassPole = 0.1;  // kg
constexpr double kTotalMass = kMassPole + kMassCart;
constexpr double kPoleHalfLength = 0.5;  // m, Gymnasium's "length" (half the pole)
constexpr double kPoleMassLength = kMassPole * kPoleHalfLength;
constexpr double kForceMag = 10.0;   // N
constexpr double kTau = 0.02;        // seconds between steps
constexpr double kXThreshold = 2.4;  // m, |x| beyond this terminates
// Gymnasium computes 12 * 2 * math.pi / 360 left to right.
constexpr double kThetaThreshold = 12 * 2 * 3.141592653589793 / 360;  // rad, ~0.2094
constexpr double kResetHalfWidth = 0.05;  // reset draws each variable from U[-0.05, 0.05]
constexpr int kV1EpisodeLimit = 500;      // CartPole-v1 truncates episodes here

// The four state variables, in Gymnasium's order.
struct CartPoleState {
  double x = 0;          // cart position, m
  double x_dot = 0;      // cart velocity, m/s
  double theta = 0;      // pole angle, rad (0 = upright)
  double theta_dot = 0;  // pole angular velocity, rad/s
};

// What a policy sees: the state cast to float32, as Gymnasium's observation.
struct Observation {
  float x, x_dot, theta, theta_dot;
};

enum class StateVariable : int { kX = 0, kXDot = 1, kTheta = 2, kThetaDot = 3 };

// Names as used on the command line and in files: x, x_dot, theta, theta_dot.
const char* StateVariableName(StateVariable v);
// Parses a name; returns false when it is not one of the four.
bool ParseStateVariable(const char* name, StateVariable* out);
double& StateComponent(CartPoleState& s, StateVariable v);
double StateComponent(const CartPoleState& s, StateVariable v);

inline Observation ToObservation(const CartPoleState& s) {
  return {static_cast<float>(s.x), static_cast<float>(s.x_dot), static_cast<float>(s.theta),
          static_cast<float>(s.theta_dot)};
}

// Gymnasium's termination box: |x| > 2.4 or |theta| > 12 degrees (strict inequalities).
inline bool IsTerminal(double x, double theta) {
  return x < -kXThreshold || x > kXThreshold || theta < -kThetaThreshold || theta > kThetaThreshold;
}
inline bool IsTerminal(const CartPoleState& s) { return IsTerminal(s.x, s.theta); }
// The same test without branches (1 = terminal), for vectorised loops.
inline uint8_t IsTerminalMask(double x, double theta) {
  return static_cast<uint8_t>((x < -kXThreshold) | (x > kXThreshold) | (theta < -kThetaThreshold) |
                              (theta > kThetaThreshold));
}

// One Euler step under action 0 (push left) or 1 (push right). Defined inline in
// cartpole_step.h for the hot loops; this is the out-of-line entry point.
CartPoleState Step(const CartPoleState& s, int action);

}  // namespace qscope
