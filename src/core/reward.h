// The paper's reward: r(s') = (1 - (x'/2.4)^2 + 1 - (theta'/0.2095)^2) / 2.
#pragma once

#include "core/cartpole.h"
#include "core/cartpole_step.h"

namespace qscope {

// Reward earned by a transition that arrives in `next` (1 upright at the centre, falling
// quadratically towards the termination bounds), computed as the reference does in Python,
// (1 - (x/2.4)**2 + 1 - (theta/0.2095)**2) / 2 with libm's pow: bit-exact with it.
double Reward(const CartPoleState& next);

}  // namespace qscope
