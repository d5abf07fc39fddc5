// A seeded Glorot-uniform 5-H-1 Q-net for tests that need some net, not a trained one.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/qnet_kernel.h"
#include "core/rng.h"

namespace qscope::test {

inline QNetWeights RandomNet(uint64_t seed, int hidden = 64) {
  Rng rng(seed);
  QNetWeights net;
  net.hidden = hidden;
  const float limit1 = std::sqrt(6.0f / (5 + hidden)), limit2 = std::sqrt(6.0f / (hidden + 1));
  for (int i = 0; i < hidden * 5; ++i) net.w1.push_back((2 * rng.UniformFloat() - 1) * limit1);
  for (int i = 0; i < hidden; ++i) net.b1.push_back(0.1f * (2 * rng.UniformFloat() - 1));
  for (int i = 0; i < hidden; ++i) net.w2.push_back((2 * rng.UniformFloat() - 1) * limit2);
  net.b2 = 0.3f;
  return net;
}

}  // namespace qscope::test
