// qscope reproduce: the paper's figures and numbers from one command (see figures/reproduce.h),
// computed in-process through src/experiment; with --plan slurm, the same stages as Slurm batch
// scripts and a submit.sh instead (figures/reproduce_plan.h, docs/cluster.md).
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "cli/command.h"
#include "cli/common.h"
#include "cli/task_flags.h"
#include "figures/reproduce.h"
#include "figures/reproduce_plan.h"
#include "store/atomic_file.h"

namespace qscope::cli {
namespace {

struct ReproduceArgs {
  std::string profile = "quick";
  std::string out;
  int threads = 0;
  bool figures_only = false;
  double figure_width_in = 0;  // 0: the paper's text width
  int figure_dpi = 0;          // 0: 300
  std::string only;            // comma-separated stage names
  std::string shard;           // K/N or auto: the sensitivity or model-error stage's part
  // --plan slurm
  std::string plan;
  std::string qscope;  // empty = this binary
  figures::SlurmPlanOptions slurm;
};

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::string Absolute(const std::string& path) {
  return std::filesystem::absolute(path).lexically_normal().string();
}

void WritePlan(const ReproduceArgs& a, const figures::Profile& profile) {
  if (a.plan != "slurm") throw UsageError("--plan", a.plan, "unknown plan (expected slurm)");
  figures::SlurmPlanOptions o = a.slurm;
  o.profile = profile;
  o.out_dir = Absolute(a.out);
  std::error_code ec;
  o.qscope = a.qscope.empty() ? std::filesystem::read_symlink("/proc/self/exe", ec).string()
                              : Absolute(a.qscope);
  if (o.qscope.empty()) throw UsageError("--qscope is required (this binary's path is unknown)");
  std::vector<std::string> files;
  try {
    MakeDirectories(o.out_dir);
    files = figures::WriteSlurmPlan(o);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  } catch (const StoreError& e) {
    throw UsageError("--out", a.out, e.what());
  }
  for (const figures::PlanJob& job : figures::PlanJobs(o)) {
    std::printf("  %-22s %s%s\n", (job.name + ".sbatch").c_str(),
                job.array > 0 ? ("array of " + std::to_string(job.array) + ": ").c_str() : "",
                job.what.c_str());
  }
  std::printf(
      "reproduce (%s): Slurm plan of %zu jobs in %s/slurm; submit with %s/slurm/submit.sh\n",
      profile.name.c_str(), files.size() - 1, o.out_dir.c_str(), o.out_dir.c_str());
}

void RunReproduce(const ReproduceArgs& a) {
  figures::ReproduceOptions o;
  if (!figures::FindProfile(a.profile, &o.profile)) {
    throw UsageError("--profile", a.profile,
                     "unknown profile (" + JoinNames(figures::ProfileNames()) + ")");
  }
  if (a.out.empty()) throw UsageError("--out is required");
  RequireInRange("--threads", a.threads, 0, kMaxThreads);
  if (!a.plan.empty()) return WritePlan(a, o.profile);
  const figures::SlurmPlanOptions defaults;
  const figures::SlurmPlanOptions& s = a.slurm;
  if (!a.qscope.empty() || s.array_size != defaults.array_size || !s.partition.empty() ||
      !s.time.empty() || !s.account.empty() || !s.qos.empty() || !s.mem.empty() ||
      s.cpus_per_task != defaults.cpus_per_task || !s.extra_sbatch.empty()) {
    throw UsageError("--qscope, --array-size and the sbatch options need --plan slurm");
  }
  try {
    MakeDirectories(a.out);
  } catch (const StoreError& e) {
    throw UsageError("--out", a.out, e.what());
  }
  RequireWritableFile("--out", a.out + "/results.md");
  std::stringstream only(a.only);
  for (std::string name; std::getline(only, name, ',');) {
    bool known = false;
    for (const auto& stage : figures::ProfileStages(o.profile)) known = known || stage.name == name;
    if (!known) {
      std::vector<std::string> names;
      for (const auto& stage : figures::ProfileStages(o.profile)) names.push_back(stage.name);
      throw UsageError("--only", a.only, "no stage '" + name + "' (" + JoinNames(names) + ")");
    }
    o.only.push_back(name);
  }
  if (!a.shard.empty()) {
    if (o.only != std::vector<std::string>{"sensitivity"} &&
        o.only != std::vector<std::string>{"model-error"})
      throw UsageError("--shard", a.shard,
                       "needs --only sensitivity or --only model-error (the sharded stages)");
    o.shard = ParseShard("--shard", a.shard, PrintProgressLine);
  }
  o.out_dir = a.out;
  o.threads = a.threads;
  o.figures_only = a.figures_only;
  o.figure_width_in = a.figure_width_in;
  o.figure_dpi = a.figure_dpi;
  o.log = PrintProgressLine;
  const auto files = figures::Reproduce(o);
  std::printf("reproduce (%s): wrote %zu files under %s%s\n", a.profile.c_str(), files.size(),
              a.out.c_str(),
              o.only.empty() || !files.empty() ? (", see " + a.out + "/results.md").c_str() : "");
}

const CommandRegistrar kRegistrar("reproduce", [](CLI::App& app) {
  auto a = std::make_shared<ReproduceArgs>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      "Run everything the paper's figures need, then write the figures and results.md (resumable)");
  cmd->add_option("--profile", a->profile,
                  "quick (minutes), paper (the paper's sizes), claims (the paper's claims "
                  "measured), claims-small (the claims in about an hour), small, tiny or "
                  "claims-tiny (tests)")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Output directory (runs/, data/, figures/, results.md)")
      ->required();
  cmd->add_option("--threads", a->threads, "Worker threads (0 = all cores)")->capture_default_str();
  cmd->add_flag("--figures-only", a->figures_only,
                "Only redraw figures and results.md from what --out holds");
  cmd->add_option("--fig-width", a->figure_width_in,
                  "Figure width in inches (default 6.3, the paper's text width)")
      ->check(CLI::Range(1.0, 40.0));
  cmd->add_option("--dpi", a->figure_dpi, "Resolution of the figures' PNGs (default 300)")
      ->check(CLI::Range(50, 1200));
  cmd->add_option("--only", a->only,
                  "Run only these stages (comma-separated: train-nfq, train-bsf, train-bsf-real, "
                  "retrain, slices, figures, results; with the claims also train-bsf-paper, "
                  "train-bsf-delta64-reward, model-error, sensitivity); the others' output must "
                  "be there");
  cmd->add_option("--shard", a->shard,
                  "With --only sensitivity or model-error: run only the K-th of N parts (K/N, "
                  "or auto: from Slurm's array task); parts may share --out");
  cmd->add_option("--plan", a->plan,
                  "slurm: write DIR/slurm/ (batch scripts of every stage, submit.sh) instead of "
                  "computing");
  cmd->add_option("--qscope", a->qscope,
                  "With --plan: the qscope binary the jobs run (default: "
                  "this one)");
  cmd->add_option("--array-size", a->slurm.array_size, "With --plan: most tasks of a job array")
      ->capture_default_str();
  cmd->add_option("--partition", a->slurm.partition, "With --plan: sbatch --partition");
  cmd->add_option("--time", a->slurm.time, "With --plan: sbatch --time of every job");
  cmd->add_option("--account", a->slurm.account, "With --plan: sbatch --account");
  cmd->add_option("--qos", a->slurm.qos, "With --plan: sbatch --qos");
  cmd->add_option("--cpus-per-task", a->slurm.cpus_per_task,
                  "With --plan: sbatch --cpus-per-task (and the jobs' --threads)")
      ->capture_default_str();
  cmd->add_option("--mem", a->slurm.mem, "With --plan: sbatch --mem (e.g. 4G)");
  cmd->add_option("--extra-sbatch", a->slurm.extra_sbatch,
                  "With --plan: more sbatch options for every job, e.g. \"--constraint=avx2\"");
  cmd->callback([a] { RunReproduce(*a); });
});

}  // namespace
}  // namespace qscope::cli
