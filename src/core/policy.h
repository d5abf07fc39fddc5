// Policies act on batches of float32 observations (Gymnasium's observation is the state cast
// to float32). Stochastic policies draw from one Rng per lane, so a lane's actions depend
// only on its own stream, never on which other lanes share its batch.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "core/qnet_kernel.h"
#include "core/rng.h"

namespace qscope {

// n observations as four parallel arrays.
struct ObservationBatch {
  const float* x;
  const float* x_dot;
  const float* theta;
  const float* theta_dot;
  int size;
};

class Policy {
 public:
  virtual ~Policy() = default;
  // Writes an action (0 = push left, 1 = push right) per observation. `lane_rngs` holds one
  // stream per observation; deterministic policies ignore it (it may be null for them).
  virtual void Act(const ObservationBatch& obs, uint8_t* actions, Rng* lane_rngs) const = 0;
  virtual bool IsStochastic() const { return false; }
  // Short human-readable name, e.g. "anti-angle" or "epsilon-greedy(0.05, greedy-net)".
  virtual std::string Describe() const = 0;
};

// Always action 0.
class PushLeftPolicy final : public Policy {
 public:
  void Act(const ObservationBatch& obs, uint8_t* actions, Rng* lane_rngs) const override;
  std::string Describe() const override { return "left"; }
};

// Pushes towards the side the pole leans to: action 1 iff theta > 0.
class AntiAnglePolicy final : public Policy {
 public:
  void Act(const ObservationBatch& obs, uint8_t* actions, Rng* lane_rngs) const override;
  std::string Describe() const override { return "anti-angle"; }
};

// Greedy with respect to a 5-H-1 Q-network: action 1 iff Q(s,1) > Q(s,0), ties to 0.
class GreedyNetPolicy final : public Policy {
 public:
  explicit GreedyNetPolicy(QNetWeights net);
  void Act(const ObservationBatch& obs, uint8_t* actions, Rng* lane_rngs) const override;
  std::string Describe() const override { return "greedy-net"; }
  const QNetWeights& net() const { return net_; }

 private:
  QNetWeights net_;
};

// With probability epsilon a uniformly random action, otherwise the base policy's.
// Per step each lane draws one uniform, plus one bit when it explores.
class EpsilonGreedyPolicy final : public Policy {
 public:
  EpsilonGreedyPolicy(std::shared_ptr<const Policy> base, double epsilon);
  void Act(const ObservationBatch& obs, uint8_t* actions, Rng* lane_rngs) const override;
  bool IsStochastic() const override { return epsilon_ > 0 || base_->IsStochastic(); }
  std::string Describe() const override;
  double epsilon() const { return epsilon_; }

 private:
  std::shared_ptr<const Policy> base_;
  double epsilon_;  // probability of a random action, in [0, 1]
};

}  // namespace qscope
