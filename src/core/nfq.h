// The paper's three algorithms as target computations plus one fit per iteration:
//   iteration 0       Q_0 fits the immediate rewards r;
//   iteration i + 1   Q_{i+1} fits targets built from Q_i, with pi_i(s) = argmax_a Q_i(s, a)
//                     (ties to action 0, as GreedyNetPolicy):
//   NFQ               r + gamma max_a' Q_i(s', a')                       (eq. 1)
//   BSF-NFQ           r + gamma Qtilde^pi_i(s', pi_i(s')) through the learned model (eq. 3)
//   BSF-NFQ-real-dyn  the same through CartPole's real equations and the paper's reward
// and r alone wherever s' is terminal. Qtilde is the K-step discounted return of eq. (2),
// K = 1000, gamma = 0.99 by default. The run loop (files, resume) lives in the CLI/store.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/evaluate.h"
#include "core/model.h"
#include "core/qnet_kernel.h"
#include "core/train.h"

namespace qscope {

enum class Algorithm { kNfq, kBsf, kBsfRealDyn };

// "nfq", "bsf", "bsf-real".
const char* AlgorithmName(Algorithm algorithm);
bool ParseAlgorithm(const std::string& name, Algorithm* out);

// horizon is K of the BSF rollouts, gamma the discount of the targets and the rollouts;
// threads, trig, cancel and progress (rollouts finished) as in RolloutSettings (rollout.h).
struct TargetOptions : RolloutSettings {
  Algorithm algorithm = Algorithm::kBsfRealDyn;
};

// Q-net inputs of the data set, 5 x N: float32 (x, x_dot, theta, theta_dot, action).
Eigen::MatrixXf QNetInputs(const TransitionDataset& dataset);

// Targets for the next fit. `q_prev` null means iteration 0 (targets = rewards). `model` is
// required for Algorithm::kBsf. Returns the targets in data set order.
std::vector<double> ComputeTargets(const TransitionDataset& dataset, const QNetWeights* q_prev,
                                   const TransitionModel* model, const TargetOptions& options);

// Seeds of a run's random pieces, derived from the run seed so that any part can be redone
// alone (resume, retraining, shards) with the same bits.
uint64_t IterationFitSeed(uint64_t run_seed, int iteration);                // {1, i}
uint64_t RetrainFitSeed(uint64_t run_seed, int iteration, int seed_index);  // {2, i, j}
uint64_t ModelFitSeed(uint64_t run_seed);                                   // {3}

}  // namespace qscope
