// The paper's data set: transitions (s, a, r, s', terminated) of a uniformly random policy on
// CartPole-v1; episodes reset on termination and are truncated (not terminated) at 500 steps.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/cartpole.h"

namespace qscope {

struct TransitionDataset {
  std::vector<CartPoleState> state;       // s_t
  std::vector<uint8_t> action;            // a_t in {0, 1}
  std::vector<double> reward;             // r(s_{t+1}), the paper's reward
  std::vector<CartPoleState> next_state;  // s_{t+1}
  std::vector<uint8_t> terminated;        // s_{t+1} is outside the termination box
  std::vector<uint8_t> truncated;         // the episode was cut at 500 steps after this one
  std::vector<int32_t> episode;           // episode index, from 0
  std::vector<int32_t> step;              // t within the episode, from 0
  uint64_t seed = 0;

  size_t size() const { return action.size(); }
};

// Collects `size` transitions from one sequential stream seeded with `seed`: the reset draws
// four uniforms in [-0.05, 0.05), each action is a fair coin.
TransitionDataset CollectRandomDataset(int size, uint64_t seed);

}  // namespace qscope
