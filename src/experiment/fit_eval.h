// One fit of a Q-net on targets plus the evaluation of its greedy policy, with a run's
// settings: the step shared by training iterations and retraining.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/evaluate.h"
#include "core/qnet_kernel.h"
#include "store/run_dir.h"

namespace qscope::experiment {

struct FitAndEvalResult {
  FitRecord fit;
  EvaluationSummary eval;
  double seconds_fit = 0, seconds_eval = 0;  // wall-clock, informative
};

// Fits on `inputs` (QNetInputs of the data set) and `targets` with config.fit and `fit_seed`,
// from `init` when given (warm start), then evaluates the greedy policy with config's
// evaluation settings.
FitAndEvalResult FitAndEvaluate(const RunConfig& config, const Eigen::MatrixXf& inputs,
                                const std::vector<double>& targets, uint64_t fit_seed,
                                const QNetWeights* init, int num_threads);

}  // namespace qscope::experiment
