// qscope train: NFQ, BSF-NFQ or BSF-NFQ-real-dyn for a number of iterations into a run
// directory (store/run_dir.h), resumable; with --seeds, one run per seed under DIR/seed_SSSS,
// splittable into --shard K/N (or auto: Slurm) parts that `qscope merge` joins. The training itself
// is experiment/train.h; this file parses, calls and reports.
#include <cstdio>

#include "cli/command.h"
#include "cli/common.h"
#include "cli/task_flags.h"
#include "core/nfq.h"
#include "experiment/train.h"
#include "store/run_dir.h"

namespace qscope::cli {
namespace {

const RunConfig kDefaults;  // the flags' defaults are the run settings' defaults

struct TrainArgs {
  std::string algo;
  int iterations = kDefaults.iterations;
  uint64_t seed = kDefaults.seed;
  std::string seeds;  // study mode
  std::string shard;
  std::string run;
  bool resume = false;
  uint64_t dataset_seed = kDefaults.dataset_seed;
  bool dataset_per_seed = false;  // study mode: each run its own data set (seed + 1)
  int dataset_size = kDefaults.dataset_size;
  int horizon = kDefaults.horizon;
  double gamma = kDefaults.gamma;
  bool warm_start = kDefaults.warm_start;
  std::string model;  // BSF-NFQ's model variant; empty = delta64
  int hidden = kDefaults.fit.hidden;
  int max_epochs = kDefaults.fit.max_epochs;
  int patience = kDefaults.fit.patience;
  int eval_episodes = kDefaults.eval_episodes;
  int eval_max_steps = kDefaults.eval_max_steps;
  uint64_t eval_seed = kDefaults.eval_seed;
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
  // the ranges run.json is read back with (store/run_dir.h), so a run started is a run resumable
  using L = RunLimits;
  RequireInRange("--iterations", a.iterations, 1, L::kMaxIterations);
  RequireInRange("--horizon", a.horizon, 1, L::kMaxHorizon);
  RequireInRange("--hidden", a.hidden, 1, L::kMaxHidden);
  RequireInRange("--max-epochs", a.max_epochs, 1, L::kMaxEpochs);
  RequireInRange("--patience", a.patience, 1, L::kMaxEpochs);
  RequireInRange("--eval-episodes", a.eval_episodes, 1, L::kMaxEvalEpisodes);
  RequireInRange("--eval-max-steps", a.eval_max_steps, 1, L::kMaxEvalSteps);
  RequireInRange("--dataset-size", a.dataset_size, 10, L::kMaxDatasetSize);
  if (!(a.gamma > 0 && a.gamma <= 1))
    throw UsageError("--gamma", FormatDouble(a.gamma), "must be in (0, 1]");
  RequireInRange("--threads", a.threads, 0, kMaxThreads);
  RequireInRange("--stop-after", a.stop_after, 0, L::kMaxIterations);
  c.iterations = a.iterations;
  c.seed = seed;
  c.dataset_seed = a.dataset_seed;
  c.dataset_size = a.dataset_size;
  c.horizon = a.horizon;
  c.gamma = a.gamma;
  c.warm_start = a.warm_start;
  if (!a.model.empty()) {
    if (!ParseModelVariant(a.model, &c.model))
      throw UsageError("--model", a.model,
                       "unknown model (expected delta64, delta64-reward or paper)");
    if (c.algorithm != Algorithm::kBsf) throw UsageError("--model applies to --algo bsf only");
  }
  c.fit.hidden = a.hidden;
  c.fit.max_epochs = a.max_epochs;
  c.fit.patience = a.patience;
  c.eval_episodes = a.eval_episodes;
  c.eval_max_steps = a.eval_max_steps;
  c.eval_seed = a.eval_seed;
  return c;
}

experiment::TrainOptions OptionsFromArgs(const TrainArgs& a) {
  experiment::TrainOptions o;
  o.resume = a.resume;
  o.stop_after = a.stop_after;
  o.num_threads = a.threads;
  if (!a.quiet) o.log = PrintProgressLine;
  return o;
}

// The library's objection to the request, as the flag it came from.
UsageError AsUsageError(const experiment::RequestError& e) {
  using Reason = experiment::RequestError::Reason;
  switch (e.reason()) {
    case Reason::kRunExists:
      return UsageError("--run", e.dir(), "already holds a run (add --resume to continue it)");
    case Reason::kSettingDiffers:
      return UsageError(
          "--resume", e.dir(),
          "run.json has a different \"" + e.detail() + "\" than this command asks for");
    case Reason::kNothingToResume:
      return UsageError("--algo is required (nfq, bsf or bsf-real) to start a new run");
    default:
      return UsageError("--run", e.dir(), e.detail());
  }
}

void RunSingle(const TrainArgs& a) {
  if (ParseShard("--shard", a.shard).count > 1)
    throw UsageError("--shard", a.shard, "needs --seeds (a single run cannot be split)");
  const bool from_run = a.resume && a.algo.empty() && RunDirectory::Exists(a.run);
  RunConfig wanted;
  if (!from_run) wanted = ConfigFromArgs(a, a.seed);
  const experiment::TrainResult r =
      experiment::TrainRun(a.run, from_run ? nullptr : &wanted, OptionsFromArgs(a));
  std::printf("%s: %d/%d iterations complete, %d successful policies\n", a.run.c_str(), r.complete,
              r.iterations, r.successful);
}

void RunStudy(const TrainArgs& a) {
  experiment::StudyRequest study;
  study.dir = a.run;
  study.shard = ParseShard("--shard", a.shard, a.quiet ? nullptr : PrintProgressLine);
  study.seeds = ParseIndexList("--seeds", a.seeds);
  study.config = ConfigFromArgs(a, 0);
  study.dataset_per_seed = a.dataset_per_seed;
  for (const auto& r : experiment::TrainStudy(study, OptionsFromArgs(a)))
    std::printf("%s: %d/%d iterations complete\n", r.dir.c_str(), r.complete, r.iterations);
}

void RunTrain(const TrainArgs& a) {
  if (a.run.empty()) throw UsageError("--run is required");
  if (a.dataset_per_seed && a.seeds.empty())
    throw UsageError("--dataset-per-seed needs --seeds (a single run has --dataset-seed)");
  try {
    if (a.seeds.empty()) {
      RunSingle(a);
    } else {
      RunStudy(a);
    }
  } catch (const experiment::RequestError& e) {
    throw AsUsageError(e);
  }
}

const CommandRegistrar kRegistrar("train", [](CLI::App& app) {
  auto a = std::make_shared<TrainArgs>();
  CLI::App* cmd =
      app.add_subcommand("train", "Run NFQ, BSF-NFQ or BSF-NFQ-real-dyn into a run directory");
  cmd->add_option("--algo", a->algo,
                  "Algorithm: nfq, bsf (learned model) or bsf-real (real dynamics)");
  cmd->add_option("--iterations", a->iterations, "Iterations (0 .. N-1)")->capture_default_str();
  cmd->add_option("--seed", a->seed, "Run seed (nets, splits, shuffles, model)")
      ->check(NonNegativeInteger())
      ->capture_default_str();
  cmd->add_option("--seeds", a->seeds,
                  "Train one run per seed (e.g. 0-2 or 0,5,9) into DIR/seed_SSSS");
  cmd->add_option("--shard", a->shard,
                  "With --seeds: run only the K-th of N parts (K/N, or auto: from Slurm's array "
                  "task or srun step)");
  cmd->add_option("--run", a->run, "Run directory");
  cmd->add_flag("--resume", a->resume,
                "Continue an interrupted run from its last complete iteration");
  cmd->add_option("--dataset-seed", a->dataset_seed, "Seed of the random-policy data set")
      ->check(NonNegativeInteger())
      ->capture_default_str();
  cmd->add_flag("--dataset-per-seed", a->dataset_per_seed,
                "With --seeds: each run collects its own data set, seeded with its run seed + 1");
  cmd->add_option("--dataset-size", a->dataset_size, "Transitions in the data set")
      ->capture_default_str();
  cmd->add_option("--horizon", a->horizon, "K: rollout steps of the BSF targets")
      ->capture_default_str();
  cmd->add_option("--gamma", a->gamma, "Discount factor")->capture_default_str();
  cmd->add_option("--model", a->model,
                  "BSF-NFQ's learned model: delta64 (default), delta64-reward or paper (four "
                  "5-16-1 sub-models and a reward net)");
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
      ->check(NonNegativeInteger())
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
