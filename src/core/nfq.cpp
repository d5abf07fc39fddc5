#include "core/nfq.h"

#include <stdexcept>

#include "core/policy.h"
#include "core/rng.h"
#include "core/rollout.h"

namespace qscope {

const char* AlgorithmName(Algorithm algorithm) {
  switch (algorithm) {
    case Algorithm::kNfq:
      return "nfq";
    case Algorithm::kBsf:
      return "bsf";
    case Algorithm::kBsfRealDyn:
      return "bsf-real";
  }
  return "?";
}

bool ParseAlgorithm(const std::string& name, Algorithm* out) {
  for (Algorithm a : {Algorithm::kNfq, Algorithm::kBsf, Algorithm::kBsfRealDyn}) {
    if (name == AlgorithmName(a)) {
      *out = a;
      return true;
    }
  }
  return false;
}

Eigen::MatrixXf QNetInputs(const TransitionDataset& d) {
  const int n = static_cast<int>(d.size());
  Eigen::MatrixXf x(5, n);
  for (int r = 0; r < n; ++r) {
    const Observation o = ToObservation(d.state[r]);
    x(0, r) = o.x;
    x(1, r) = o.x_dot;
    x(2, r) = o.theta;
    x(3, r) = o.theta_dot;
    x(4, r) = static_cast<float>(d.action[r]);
  }
  return x;
}

std::vector<double> ComputeTargets(const TransitionDataset& d, const QNetWeights* q_prev,
                                   const TransitionModel* model, const TargetOptions& options) {
  const int n = static_cast<int>(d.size());
  std::vector<double> targets(d.reward.begin(), d.reward.end());
  if (!q_prev) return targets;
  if (!q_prev->IsConsistent()) throw std::invalid_argument("ComputeTargets: inconsistent Q-net");
  // rows whose s' is not terminal bootstrap or roll out; terminal rows keep r alone
  std::vector<int> rows;
  for (int r = 0; r < n; ++r) {
    if (!d.terminated[r]) rows.push_back(r);
  }
  const int m = static_cast<int>(rows.size());
  if (options.algorithm == Algorithm::kNfq) {
    std::vector<float> x(m), x_dot(m), theta(m), theta_dot(m), q0(m), q1(m);
    for (int k = 0; k < m; ++k) {
      const Observation o = ToObservation(d.next_state[rows[k]]);
      x[k] = o.x;
      x_dot[k] = o.x_dot;
      theta[k] = o.theta;
      theta_dot[k] = o.theta_dot;
    }
    EvaluateQBothActions(*q_prev, m, x.data(), x_dot.data(), theta.data(), theta_dot.data(),
                         q0.data(), q1.data());
    for (int k = 0; k < m; ++k) {
      const double best = std::max(static_cast<double>(q0[k]), static_cast<double>(q1[k]));
      targets[rows[k]] = d.reward[rows[k]] + options.gamma * best;
    }
    return targets;
  }
  if (options.algorithm == Algorithm::kBsf && !model) {
    throw std::invalid_argument("ComputeTargets: BSF-NFQ needs a transition model");
  }
  std::vector<RolloutLane> lanes(m);
  for (int k = 0; k < m; ++k) lanes[k] = {d.next_state[rows[k]], -1};
  const RolloutOptions ro{options, /*seed=*/0};  // greedy policies draw nothing
  const GreedyNetPolicy policy(*q_prev);
  std::vector<RolloutOutcome> outcomes;
  const bool complete =
      options.algorithm == Algorithm::kBsf
          ? RunRollouts(ModelDynamics(*model), policy, lanes, ro, &outcomes)
          : RunRollouts(CartPoleDynamics(options.trig), policy, lanes, ro, &outcomes);
  if (!complete) throw std::runtime_error("ComputeTargets: cancelled");
  for (int k = 0; k < m; ++k) {
    targets[rows[k]] = d.reward[rows[k]] + options.gamma * outcomes[k].discounted_return;
  }
  return targets;
}

uint64_t IterationFitSeed(uint64_t run_seed, int iteration) {
  return DeriveSeed(run_seed, {1, static_cast<uint64_t>(iteration)});
}
uint64_t RetrainFitSeed(uint64_t run_seed, int iteration, int seed_index) {
  return DeriveSeed(run_seed,
                    {2, static_cast<uint64_t>(iteration), static_cast<uint64_t>(seed_index)});
}
uint64_t ModelFitSeed(uint64_t run_seed) { return DeriveSeed(run_seed, {3}); }

}  // namespace qscope
