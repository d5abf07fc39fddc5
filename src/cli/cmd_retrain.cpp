// qscope retrain: refits listed iterations of a run on their saved targets with fresh seeds
// and evaluates each resulting policy (the paper's Fig. 2 data), into DIR/retrain/. Finished
// (iteration, seed) tasks are skipped, so an interrupted job continues where it stopped;
// --shard K/N runs one of N disjoint parts (task t = (iteration, seed) in list order).
#include <chrono>
#include <cstdio>

#include "cli/command.h"
#include "cli/common.h"
#include "cli/train_common.h"
#include "core/nfq.h"
#include "store/atomic_file.h"
#include "store/run_dir.h"

namespace qscope::cli {
namespace {

struct RetrainArgs {
  std::string run;
  std::string iterations;
  int seeds = 100;
  std::string shard;
  int threads = 0;
  bool quiet = false;
};

void RunRetrain(const RetrainArgs& a) {
  if (a.run.empty()) throw UsageError("--run is required");
  if (a.iterations.empty()) throw UsageError("--iterations is required (e.g. 1-20)");
  if (a.seeds < 1) throw UsageError("--seeds", std::to_string(a.seeds), "must be at least 1");
  if (a.threads < 0) throw UsageError("--threads", std::to_string(a.threads), "must be >= 0");
  int shard_k, shard_n;
  ParseShard("--shard", a.shard, &shard_k, &shard_n);
  const std::vector<int> iterations = ParseIndexList("--iterations", a.iterations);
  if (!RunDirectory::Exists(a.run))
    throw UsageError("--run", a.run, "no run.json (not a run directory)");
  const RunDirectory run(a.run);
  const int complete = run.CountCompleteIterations();
  for (int i : iterations) {
    if (i >= complete) {
      throw UsageError("--iterations", a.iterations,
                       "iteration " + std::to_string(i) + " is not complete in the run (it has " +
                           std::to_string(complete) + ")");
    }
  }
  try {
    MakeDirectories(a.run + "/retrain");
    CheckWritable(a.run + "/retrain/x");
  } catch (const StoreError& e) {
    throw UsageError("--run", a.run, e.what());
  }
  const TransitionDataset dataset = run.ReadDataset();
  const Eigen::MatrixXf inputs = QNetInputs(dataset);
  const int num_tasks = static_cast<int>(iterations.size()) * a.seeds;
  const std::vector<int> mine = ShardTasks(num_tasks, shard_k, shard_n);
  std::vector<int> todo;
  for (int t : mine) {
    if (!run.HasRetrain(iterations[t / a.seeds], t % a.seeds)) todo.push_back(t);
  }
  if (!a.quiet && todo.size() < mine.size()) {
    std::fprintf(stderr, "retrain: %zu of %zu tasks already done, skipping them\n",
                 mine.size() - todo.size(), mine.size());
  }
  const auto start = std::chrono::steady_clock::now();
  int cached_iteration = -1;
  std::vector<double> targets;
  int ran = 0;
  for (int t : todo) {
    const int i = iterations[t / a.seeds], j = t % a.seeds;
    if (i != cached_iteration) {
      targets = run.ReadIteration(i, true).targets;
      cached_iteration = i;
    }
    const auto t0 = std::chrono::steady_clock::now();
    FitAndEvalResult fe = FitAndEvaluate(
        run.config(), inputs, targets, RetrainFitSeed(run.config().seed, i, j), nullptr, a.threads);
    RetrainRecord r;
    r.iteration = i;
    r.seed_index = j;
    r.fit = std::move(fe.fit);
    r.eval = fe.eval;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    run.WriteRetrain(r);
    ++ran;
    if (!a.quiet) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr,
                   "retrain %d/%zu: iteration %d seed %d  fit %d epochs%s (val %.3g)  eval mean "
                   "%.1f, %.1f%% full%s  | %s left\n",
                   ran, todo.size(), i, j, r.fit.epochs, r.fit.hit_cap ? " (HIT CAP)" : "",
                   r.fit.best_val, r.eval.mean_return, 100 * r.eval.fraction_full,
                   r.eval.successful ? " SUCCESS" : "",
                   FormatDuration(elapsed / ran * (todo.size() - ran)).c_str());
    }
  }
  run.WriteRetrainCsv();
  std::printf("%s: %d retrains run, %zu in this part, retrain.csv rewritten\n", a.run.c_str(), ran,
              mine.size());
}

const CommandRegistrar kRegistrar("retrain", [](CLI::App& app) {
  auto a = std::make_shared<RetrainArgs>();
  CLI::App* cmd = app.add_subcommand(
      "retrain", "Refit saved iterations on their targets with fresh seeds and evaluate each");
  cmd->add_option("--run", a->run, "Run directory");
  cmd->add_option("--iterations", a->iterations, "Iterations to refit, e.g. 1-20 or 3,18,19");
  cmd->add_option("--seeds", a->seeds, "Fresh seeds per iteration (seed indices 0 .. N-1)")
      ->capture_default_str();
  cmd->add_option("--shard", a->shard, "Run only the K-th of N parts (K/N)");
  cmd->add_option("--threads", a->threads, "Worker threads (0 = all cores)")->capture_default_str();
  cmd->add_flag("--quiet", a->quiet, "No progress lines");
  cmd->callback([a] { RunRetrain(*a); });
});

}  // namespace
}  // namespace qscope::cli
