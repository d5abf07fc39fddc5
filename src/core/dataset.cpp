#include "core/dataset.h"

#include <stdexcept>

#include "core/cartpole_step.h"
#include "core/evaluate.h"
#include "core/reward.h"
#include "core/rng.h"

namespace qscope {

namespace {

void Reserve(int size, TransitionDataset& d) {
  d.state.reserve(size);
  d.action.reserve(size);
  d.reward.reserve(size);
  d.next_state.reserve(size);
  d.terminated.reserve(size);
  d.truncated.reserve(size);
  d.episode.reserve(size);
  d.step.reserve(size);
}

}  // namespace

TransitionDataset CollectRandomDataset(int size, uint64_t seed) {
  if (size <= 0) throw std::invalid_argument("CollectRandomDataset: size must be positive");
  TransitionDataset d;
  d.seed = seed;
  Reserve(size, d);
  Rng rng(seed);
  CartPoleState s = DrawResetState(rng);
  int episode = 0, t = 0;
  for (int i = 0; i < size; ++i) {
    const int a = rng.Bit();
    const CartPoleState next = Step(s, a);
    const bool terminated = IsTerminal(next);
    const bool truncated = !terminated && t + 1 >= kV1EpisodeLimit;
    d.state.push_back(s);
    d.action.push_back(static_cast<uint8_t>(a));
    d.reward.push_back(Reward(next));
    d.next_state.push_back(next);
    d.terminated.push_back(terminated);
    d.truncated.push_back(truncated);
    d.episode.push_back(episode);
    d.step.push_back(t);
    if (terminated || truncated) {
      s = DrawResetState(rng);
      ++episode;
      t = 0;
    } else {
      s = next;
      ++t;
    }
  }
  return d;
}

}  // namespace qscope
