#include "experiment/retrain.h"

#include <chrono>
#include <stdexcept>
#include <string>

#include "core/nfq.h"
#include "experiment/fit_eval.h"
#include "store/atomic_file.h"

namespace qscope::experiment {
namespace {

using Clock = std::chrono::steady_clock;

void RequireComplete(const RunDirectory& run, const std::vector<int>& iterations) {
  const int complete = run.CountCompleteIterations();
  for (int i : iterations) {
    if (i < 0 || i >= complete) {
      throw RequestError(RequestError::Reason::kIterationIncomplete, run.path(),
                         "iteration " + std::to_string(i) + " is not complete in the run (it has " +
                             std::to_string(complete) + ")");
    }
  }
}

void RequireWritableRetrainDir(const RunDirectory& run) {
  try {
    MakeDirectories(run.path() + "/retrain");
    CheckWritable(run.path() + "/retrain/x");
  } catch (const StoreError& e) {
    throw RequestError(RequestError::Reason::kNotWritable, run.path(), e.what());
  }
}

std::string TaskLine(int ran, size_t todo, const RetrainRecord& r, double seconds_left) {
  return Printf(
      "retrain %d/%zu: iteration %d seed %d  fit %d epochs%s (val %.3g)  eval mean %.1f, %.1f%% "
      "full%s  | %s left",
      ran, todo, r.iteration, r.seed_index, r.fit.epochs, r.fit.hit_cap ? " (HIT CAP)" : "",
      r.fit.best_val, r.eval.mean_return, 100 * r.eval.fraction_full,
      r.eval.successful ? " SUCCESS" : "", FormatDuration(seconds_left).c_str());
}

}  // namespace

RetrainResult Retrain(const RunDirectory& run, const RetrainRequest& request,
                      const JobControl& control) {
  if (request.seeds < 1) throw std::invalid_argument("Retrain: seeds must be at least 1");
  RequireComplete(run, request.iterations);
  RequireWritableRetrainDir(run);
  const TransitionDataset dataset = run.ReadDataset();
  const Eigen::MatrixXf inputs = QNetInputs(dataset);
  const int seeds = request.seeds;
  const std::vector<int> mine =
      ShardTasks(static_cast<int>(request.iterations.size()) * seeds, request.shard);
  std::vector<int> todo;
  for (int t : mine) {
    if (!run.HasRetrain(request.iterations[t / seeds], t % seeds)) todo.push_back(t);
  }
  if (control.log && todo.size() < mine.size()) {
    control.log(Printf("retrain: %zu of %zu tasks already done, skipping them",
                       mine.size() - todo.size(), mine.size()));
  }
  const auto start = Clock::now();
  int cached_iteration = -1;
  std::vector<double> targets;
  RetrainResult result;
  result.in_part = static_cast<int>(mine.size());
  for (int t : todo) {
    const int i = request.iterations[t / seeds], j = t % seeds;
    if (i != cached_iteration) {
      targets = run.ReadIteration(i, true).targets;
      cached_iteration = i;
    }
    const auto t0 = Clock::now();
    FitAndEvalResult fe =
        FitAndEvaluate(run.config(), inputs, targets, RetrainFitSeed(run.config().seed, i, j),
                       nullptr, control.num_threads);
    RetrainRecord r;
    r.iteration = i;
    r.seed_index = j;
    r.fit = std::move(fe.fit);
    r.eval = fe.eval;
    r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    run.WriteRetrain(r);
    ++result.ran;
    if (control.log) {
      const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
      control.log(
          TaskLine(result.ran, todo.size(), r, elapsed / result.ran * (todo.size() - result.ran)));
    }
  }
  run.WriteRetrainCsv();
  return result;
}

}  // namespace qscope::experiment
