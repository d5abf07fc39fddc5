#include "experiment/fit_eval.h"

#include <chrono>

#include "core/mlp.h"
#include "core/policy.h"
#include "core/train.h"

namespace qscope::experiment {

FitAndEvalResult FitAndEvaluate(const RunConfig& config, const Eigen::MatrixXf& inputs,
                                const std::vector<double>& targets, uint64_t fit_seed,
                                const QNetWeights* init, int num_threads) {
  FitAndEvalResult out;
  Eigen::RowVectorXf y(targets.size());
  for (size_t k = 0; k < targets.size(); ++k) y[k] = static_cast<float>(targets[k]);
  FitOptions fo = config.fit;
  fo.seed = fit_seed;
  const auto t0 = std::chrono::steady_clock::now();
  FitResult fit;
  if (init) {
    const Mlp start = Mlp::FromQNetWeights(*init);
    fit = FitMlp(inputs, y, fo, &start);
  } else {
    fit = FitMlp(inputs, y, fo);
  }
  const auto t1 = std::chrono::steady_clock::now();
  out.fit = ToFitRecord(fit, fit_seed);
  EvaluationOptions eo;
  eo.num_episodes = config.eval_episodes;
  eo.max_steps = config.eval_max_steps;
  eo.seed = config.eval_seed;
  eo.num_threads = num_threads;
  out.eval = EvaluatePolicy(GreedyNetPolicy(out.fit.net), eo);
  const auto t2 = std::chrono::steady_clock::now();
  out.seconds_fit = std::chrono::duration<double>(t1 - t0).count();
  out.seconds_eval = std::chrono::duration<double>(t2 - t1).count();
  return out;
}

}  // namespace qscope::experiment
