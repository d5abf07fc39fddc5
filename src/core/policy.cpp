#include "core/policy.h"

#include <cstdio>
#include <stdexcept>

namespace qscope {

void PushLeftPolicy::Act(const ObservationBatch& obs, uint8_t* actions, Rng*) const {
  for (int i = 0; i < obs.size; ++i) actions[i] = 0;
}

void AntiAnglePolicy::Act(const ObservationBatch& obs, uint8_t* actions, Rng*) const {
  for (int i = 0; i < obs.size; ++i) actions[i] = obs.theta[i] > 0.0f ? 1 : 0;
}

GreedyNetPolicy::GreedyNetPolicy(QNetWeights net) : net_(std::move(net)) {
  if (!net_.IsConsistent()) throw std::invalid_argument("GreedyNetPolicy: inconsistent weights");
}

void GreedyNetPolicy::Act(const ObservationBatch& obs, uint8_t* actions, Rng*) const {
  GreedyActions(net_, obs.size, obs.x, obs.x_dot, obs.theta, obs.theta_dot, actions);
}

EpsilonGreedyPolicy::EpsilonGreedyPolicy(std::shared_ptr<const Policy> base, double epsilon)
    : base_(std::move(base)), epsilon_(epsilon) {
  if (!base_) throw std::invalid_argument("EpsilonGreedyPolicy: no base policy");
  if (!(epsilon >= 0 && epsilon <= 1)) {
    throw std::invalid_argument("EpsilonGreedyPolicy: epsilon outside [0, 1]");
  }
}

void EpsilonGreedyPolicy::Act(const ObservationBatch& obs, uint8_t* actions, Rng* lane_rngs) const {
  base_->Act(obs, actions, lane_rngs);
  if (epsilon_ <= 0) return;
  for (int i = 0; i < obs.size; ++i) {
    if (lane_rngs[i].Uniform() < epsilon_) actions[i] = static_cast<uint8_t>(lane_rngs[i].Bit());
  }
}

std::string EpsilonGreedyPolicy::Describe() const {
  char buf[64];
  std::snprintf(buf, sizeof buf, "epsilon-greedy(%g, ", epsilon_);
  return buf + base_->Describe() + ")";
}

}  // namespace qscope
