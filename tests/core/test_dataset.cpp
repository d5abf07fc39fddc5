#include <catch2/catch.hpp>
#include <cstring>

#include "core/cartpole_step.h"
#include "core/dataset.h"
#include "core/reward.h"

using namespace qscope;

TEST_CASE("random data set: consistent transitions, resets, truncation at 500", "[core][dataset]") {
  const TransitionDataset d = CollectRandomDataset(20000, 42);
  REQUIRE(d.size() == 20000);
  int terminated = 0, resets = 0, ones = 0;
  for (size_t i = 0; i < d.size(); ++i) {
    const CartPoleState next = Step(d.state[i], d.action[i]);
    REQUIRE(std::memcmp(&next, &d.next_state[i], sizeof next) == 0);
    REQUIRE(d.terminated[i] == (IsTerminal(next) ? 1 : 0));
    REQUIRE(d.reward[i] == Reward(next));
    REQUIRE(d.step[i] < kV1EpisodeLimit);
    REQUIRE(d.truncated[i] == (!d.terminated[i] && d.step[i] == kV1EpisodeLimit - 1 ? 1 : 0));
    REQUIRE_FALSE(IsTerminal(d.state[i]));
    terminated += d.terminated[i];
    ones += d.action[i];
    if (i + 1 < d.size()) {
      if (d.terminated[i] || d.truncated[i]) {
        ++resets;
        REQUIRE(d.episode[i + 1] == d.episode[i] + 1);
        REQUIRE(d.step[i + 1] == 0);
        REQUIRE(std::abs(d.state[i + 1].theta) <= kResetHalfWidth);
      } else {
        REQUIRE(std::memcmp(&d.state[i + 1], &d.next_state[i], sizeof next) == 0);
      }
    }
  }
  // a random policy topples the pole after about 22 steps on average
  CHECK(terminated > 20000 / 40);
  CHECK(terminated < 20000 / 10);
  CHECK(ones > 9700);
  CHECK(ones < 10300);
  CHECK(resets >= terminated);
}

TEST_CASE("same seed gives the same data set, another seed other data", "[core][dataset]") {
  const auto a = CollectRandomDataset(3000, 1), b = CollectRandomDataset(3000, 1),
             c = CollectRandomDataset(3000, 2);
  REQUIRE(std::memcmp(a.state.data(), b.state.data(), a.size() * sizeof(CartPoleState)) == 0);
  REQUIRE(a.action == b.action);
  CHECK(a.action != c.action);
}
