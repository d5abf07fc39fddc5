// qscope train: NFQ, BSF-NFQ or BSF-NFQ-real-dyn for a number of iterations into a run
// directory (store/run_dir.h), resumable; with --seeds, one run per seed under DIR/seed_SSSS,
// splittable into --shard K/N parts that `qscope merge` joins.
#include <chrono>
#include <cstdio>

#include "cli/command.h"
#include "cli/common.h"
#include "cli/train_common.h"
#include "core/dataset.h"
#include "core/nfq.h"
#include "store/atomic_file.h"
#include "store/run_dir.h"

namespace qscope::cli {
namespace {

struct TrainArgs {
  std::string algo;
  int iterations = 100;
  uint64_t seed = 0;
  std::string seeds;  // study mode
  std::string shard;
  std::string run;
  bool resume = false;
  uint64_t dataset_seed = 0;
  int dataset_size = 20000;
  int horizon = 1000;
  double gamma = 0.99;
  bool warm_start = false;
  int hidden = 64;
  int max_epochs = 2000;
  int patience = 50;
  int eval_episodes = 1000;
  int eval_max_steps = 5000;
  uint64_t eval_seed = 0;
  int threads = 0;
  int stop_after = 0;  // 0 = no limit
  bool quiet = false;
};

RunConfig ConfigFromArgs(const TrainArgs& a, uint64_t seed) {
  RunConfig c;
  if (a.algo.empty()) throw UsageError("--algo is required (nfq, bsf or bsf-real)");
  if (!ParseAlgorithm(a.algo, &c.algorithm)) {
    throw UsageError("--algo", a.algo, "unknown algorithm (expected nfq, bsf or bsf-real)");
  }
  auto positive = [](const char* flag, int v) {
    if (v < 1) throw UsageError(flag, std::to_string(v), "must be at least 1");
  };
  positive("--iterations", a.iterations);
  positive("--horizon", a.horizon);
  positive("--hidden", a.hidden);
  positive("--max-epochs", a.max_epochs);
  positive("--patience", a.patience);
  positive("--eval-episodes", a.eval_episodes);
  positive("--eval-max-steps", a.eval_max_steps);
  if (a.dataset_size < 10)
    throw UsageError("--dataset-size", std::to_string(a.dataset_size), "must be at least 10");
  if (!(a.gamma > 0 && a.gamma <= 1))
    throw UsageError("--gamma", FormatDouble(a.gamma), "must be in (0, 1]");
  if (a.threads < 0) throw UsageError("--threads", std::to_string(a.threads), "must be >= 0");
  if (a.stop_after < 0)
    throw UsageError("--stop-after", std::to_string(a.stop_after), "must be >= 0");
  c.iterations = a.iterations;
  c.seed = seed;
  c.dataset_seed = a.dataset_seed;
  c.dataset_size = a.dataset_size;
  c.horizon = a.horizon;
  c.gamma = a.gamma;
  c.warm_start = a.warm_start;
  c.fit.hidden = a.hidden;
  c.fit.max_epochs = a.max_epochs;
  c.fit.patience = a.patience;
  c.eval_episodes = a.eval_episodes;
  c.eval_max_steps = a.eval_max_steps;
  c.eval_seed = a.eval_seed;
  return c;
}

// Trains (or continues) one run in `dir`. Returns the number of complete iterations.
// `wanted` null: resume with the settings in run.json.
int TrainOne(const TrainArgs& a, const RunConfig* wanted, const std::string& dir,
             const std::string& label) {
  RunDirectory run = [&] {
    if (RunDirectory::Exists(dir)) {
      if (!a.resume)
        throw UsageError("--run", dir, "already holds a run (add --resume to continue it)");
      RunDirectory existing(dir);
      // the numbers are fixed by run.json; a conflicting request is an error, not a silent change
      const std::string diff = wanted ? FirstDifferentSetting(existing.config(), *wanted) : "";
      if (!diff.empty()) {
        throw UsageError("--resume", dir,
                         "run.json has a different \"" + diff + "\" than this command asks for");
      }
      return existing;
    }
    if (!wanted) throw UsageError("--algo is required (nfq, bsf or bsf-real) to start a new run");
    try {
      MakeDirectories(dir);
      CheckWritable(dir + "/run.json");
    } catch (const StoreError& e) {
      throw UsageError("--run", dir, e.what());
    }
    return RunDirectory::Create(dir, *wanted,
                                CollectRandomDataset(wanted->dataset_size, wanted->dataset_seed));
  }();
  const RunConfig& c = run.config();
  const TransitionDataset dataset = run.ReadDataset();
  const Eigen::MatrixXf inputs = QNetInputs(dataset);
  TransitionModel model;
  if (c.algorithm == Algorithm::kBsf) {
    if (run.HasModel()) {
      model = run.ReadModel();
    } else {
      const auto t0 = std::chrono::steady_clock::now();
      std::vector<FitResult> fits;
      FitOptions fo = c.fit;
      model = FitTransitionModel(dataset, fo, ModelFitSeed(c.seed), &fits);
      run.WriteModel(model, fits);
      if (!a.quiet) {
        std::fprintf(
            stderr,
            "%s: transition model fitted (epochs %d/%d/%d/%d, val %.2e/%.2e/%.2e/%.2e) in %.1fs\n",
            label.c_str(), fits[0].epochs, fits[1].epochs, fits[2].epochs, fits[3].epochs,
            fits[0].best_val, fits[1].best_val, fits[2].best_val, fits[3].best_val,
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
    }
  }
  int done = run.CountCompleteIterations();
  QNetWeights prev;
  if (done > 0) prev = run.ReadIteration(done - 1, false).fit.net;
  if (done > 0 && !a.quiet)
    std::fprintf(stderr, "%s: resuming after iteration %d\n", label.c_str(), done - 1);
  const auto start = std::chrono::steady_clock::now();
  int ran = 0;
  for (int i = done; i < c.iterations; ++i) {
    if (a.stop_after > 0 && ran >= a.stop_after) break;
    const auto t0 = std::chrono::steady_clock::now();
    TargetOptions to;
    to.algorithm = c.algorithm;
    to.horizon = c.horizon;
    to.gamma = c.gamma;
    to.num_threads = a.threads;
    IterationRecord r;
    r.iteration = i;
    r.targets = ComputeTargets(dataset, i == 0 ? nullptr : &prev,
                               c.algorithm == Algorithm::kBsf ? &model : nullptr, to);
    const auto t1 = std::chrono::steady_clock::now();
    FitAndEvalResult fe = FitAndEvaluate(c, inputs, r.targets, IterationFitSeed(c.seed, i),
                                         c.warm_start && i > 0 ? &prev : nullptr, a.threads);
    r.fit = std::move(fe.fit);
    r.eval = fe.eval;
    r.seconds_targets = std::chrono::duration<double>(t1 - t0).count();
    r.seconds_fit = fe.seconds_fit;
    r.seconds_eval = fe.seconds_eval;
    run.WriteIteration(r);
    run.WriteMetrics();
    prev = r.fit.net;
    ++ran;
    if (!a.quiet) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const int remaining = c.iterations - i - 1;
      std::fprintf(
          stderr,
          "%s: iteration %d/%d  targets %.1fs  fit %d epochs%s (val %.3g) %.1fs  eval mean %.1f, "
          "%.1f%% full%s %.1fs  | %s left\n",
          label.c_str(), i, c.iterations - 1, r.seconds_targets, r.fit.epochs,
          r.fit.hit_cap ? " (HIT CAP)" : "", r.fit.best_val, r.seconds_fit, r.eval.mean_return,
          100 * r.eval.fraction_full, r.eval.successful ? " SUCCESS" : "", r.seconds_eval,
          FormatDuration(elapsed / ran * remaining).c_str());
    }
  }
  return run.CountCompleteIterations();
}

void RunTrain(const TrainArgs& a) {
  if (a.run.empty()) throw UsageError("--run is required");
  int shard_k, shard_n;
  ParseShard("--shard", a.shard, &shard_k, &shard_n);
  if (a.seeds.empty()) {
    if (shard_n > 1)
      throw UsageError("--shard", a.shard, "needs --seeds (a single run cannot be split)");
    const bool from_run = a.resume && a.algo.empty() && RunDirectory::Exists(a.run);
    RunConfig wanted;
    if (!from_run) wanted = ConfigFromArgs(a, a.seed);
    const std::string label =
        from_run ? std::string(AlgorithmName(RunDirectory(a.run).config().algorithm))
                 : std::string(AlgorithmName(wanted.algorithm));
    const int done = TrainOne(a, from_run ? nullptr : &wanted, a.run, label);
    RunDirectory run(a.run);
    int successes = 0;
    for (int i = 0; i < done; ++i) successes += run.ReadIteration(i, false).eval.successful ? 1 : 0;
    std::printf("%s: %d/%d iterations complete, %d successful policies\n", a.run.c_str(), done,
                run.config().iterations, successes);
    return;
  }
  const std::vector<int> seeds = ParseIndexList("--seeds", a.seeds);
  for (int t : ShardTasks(static_cast<int>(seeds.size()), shard_k, shard_n)) {
    const uint64_t seed = static_cast<uint64_t>(seeds[t]);
    const RunConfig c = ConfigFromArgs(a, seed);
    char sub[32];
    std::snprintf(sub, sizeof sub, "/seed_%04d", seeds[t]);
    const std::string dir = a.run + sub;
    const int done = TrainOne(
        a, &c, dir, std::string(AlgorithmName(c.algorithm)) + " seed " + std::to_string(seed));
    std::printf("%s: %d/%d iterations complete\n", dir.c_str(), done, c.iterations);
  }
  WriteStudyCsv(a.run);
}

const CommandRegistrar kRegistrar("train", [](CLI::App& app) {
  auto a = std::make_shared<TrainArgs>();
  CLI::App* cmd =
      app.add_subcommand("train", "Run NFQ, BSF-NFQ or BSF-NFQ-real-dyn into a run directory");
  cmd->add_option("--algo", a->algo,
                  "Algorithm: nfq, bsf (learned model) or bsf-real (real dynamics)");
  cmd->add_option("--iterations", a->iterations, "Iterations (0 .. N-1)")->capture_default_str();
  cmd->add_option("--seed", a->seed, "Run seed (nets, splits, shuffles, model)")
      ->capture_default_str();
  cmd->add_option("--seeds", a->seeds,
                  "Train one run per seed (e.g. 0-2 or 0,5,9) into DIR/seed_SSSS");
  cmd->add_option("--shard", a->shard, "With --seeds: run only the K-th of N parts (K/N)");
  cmd->add_option("--run", a->run, "Run directory");
  cmd->add_flag("--resume", a->resume,
                "Continue an interrupted run from its last complete iteration");
  cmd->add_option("--dataset-seed", a->dataset_seed, "Seed of the random-policy data set")
      ->capture_default_str();
  cmd->add_option("--dataset-size", a->dataset_size, "Transitions in the data set")
      ->capture_default_str();
  cmd->add_option("--horizon", a->horizon, "K: rollout steps of the BSF targets")
      ->capture_default_str();
  cmd->add_option("--gamma", a->gamma, "Discount factor")->capture_default_str();
  cmd->add_flag("--warm-start", a->warm_start, "Start each fit from the previous iteration's net");
  cmd->add_option("--hidden", a->hidden, "Hidden units of the Q-nets")->capture_default_str();
  cmd->add_option("--max-epochs", a->max_epochs, "Epoch cap per fit")->capture_default_str();
  cmd->add_option("--patience", a->patience, "Early-stopping patience in epochs")
      ->capture_default_str();
  cmd->add_option("--eval-episodes", a->eval_episodes, "Evaluation episodes")
      ->capture_default_str();
  cmd->add_option("--eval-max-steps", a->eval_max_steps, "Evaluation episode length cap")
      ->capture_default_str();
  cmd->add_option("--eval-seed", a->eval_seed, "Seed of the evaluation start states")
      ->capture_default_str();
  cmd->add_option("--threads", a->threads,
                  "Worker threads (0 = all cores); results do not depend on it")
      ->capture_default_str();
  cmd->add_option("--stop-after", a->stop_after,
                  "Stop after this many new iterations (0 = run to the end)")
      ->capture_default_str();
  cmd->add_flag("--quiet", a->quiet, "No progress lines");
  cmd->callback([a] { RunTrain(*a); });
});

}  // namespace
}  // namespace qscope::cli
