// The Slurm plan of a profile: jobs from the stage table, then their batch scripts and submit.sh.
//
// Section index: checked options | the jobs of a stage | PlanJobs | batch scripts | submit.sh |
// WriteSlurmPlan
#include "figures/reproduce_plan.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <stdexcept>

#include "store/atomic_file.h"

namespace qscope::figures {
namespace {

// ---- checked options ----

// `value` of `flag` unless it fails `pattern` (a whole-string regex).
void RequireMatch(const char* flag, const std::string& value, const char* pattern,
                  const std::string& expected) {
  if (!std::regex_match(value, std::regex(pattern))) {
    throw std::invalid_argument(std::string(flag) + " " + value + ": " + expected);
  }
}

// Paths go into #SBATCH lines (where % starts a file-name pattern) and shell lines.
void RequirePlainPath(const char* flag, const std::string& path) {
  if (path.empty() || path[0] != '/')
    throw std::invalid_argument(std::string(flag) + " " + path + ": must be an absolute path");
  RequireMatch(flag, path, "[A-Za-z0-9_./+,=@:-]+",
               "the job scripts need a path of letters, digits and _./+,=@:- only");
}

// "--constraint=avx2 --nice 10" as one #SBATCH line per option (a word without a leading dash
// is the previous option's value).
std::vector<std::string> ExtraSbatchLines(const std::string& extra) {
  if (extra.find_first_of("'\"\\`$;|&<>#\n") != std::string::npos) {
    throw std::invalid_argument("--extra-sbatch " + extra +
                                ": only options and values, no quotes or shell characters");
  }
  std::vector<std::string> lines;
  size_t i = 0;
  while (i < extra.size()) {
    const size_t start = extra.find_first_not_of(" \t", i);
    if (start == std::string::npos) break;
    const size_t end = std::min(extra.find_first_of(" \t", start), extra.size());
    const std::string word = extra.substr(start, end - start);
    if (word[0] == '-') {
      lines.push_back(word);
    } else if (lines.empty()) {
      throw std::invalid_argument("--extra-sbatch " + extra + ": '" + word +
                                  "' is not an option (options start with -)");
    } else {
      lines.back() += " " + word;
    }
    i = end;
  }
  return lines;
}

void CheckOptions(const SlurmPlanOptions& o) {
  RequirePlainPath("--out", o.out_dir);
  RequirePlainPath("--qscope", o.qscope);
  if (o.array_size < 1)
    throw std::invalid_argument("--array-size " + std::to_string(o.array_size) + ": must be >= 1");
  if (o.cpus_per_task < 1) {
    throw std::invalid_argument("--cpus-per-task " + std::to_string(o.cpus_per_task) +
                                ": must be >= 1");
  }
  const char* name = "[A-Za-z0-9_.,-]+";
  if (!o.partition.empty()) RequireMatch("--partition", o.partition, name, "not a partition name");
  if (!o.account.empty()) RequireMatch("--account", o.account, name, "not an account name");
  if (!o.qos.empty()) RequireMatch("--qos", o.qos, name, "not a QOS name");
  if (!o.time.empty()) {
    RequireMatch("--time", o.time, "([0-9]+-)?[0-9]+(:[0-9]+){0,2}",
                 "not a Slurm time (MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS)");
  }
  if (!o.mem.empty())
    RequireMatch("--mem", o.mem, "[0-9]+[KMGT]?", "not a Slurm memory size (e.g. 4G, 500M)");
  ExtraSbatchLines(o.extra_sbatch);
}

// Shortest decimal text that reads back to the same double.
std::string ShortestDouble(double v) {
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

// ---- the jobs of a stage ----

std::string Str(int v) { return std::to_string(v); }

// "0-5" (or "0") for 0 .. n - 1.
std::string IndexRange(int n) { return n == 1 ? "0" : "0-" + Str(n - 1); }

// The part directory of task $SLURM_ARRAY_TASK_ID of an n-task array of stage `stage`; named by
// the task id (a requeued task gets it again) and the count (a plan with another array size
// does not take these parts for its own).
std::string PartDir(const std::string& stage, int n, const std::string& task) {
  return "$PLAN/parts/" + stage + "/task_" + task + "_of_" + Str(n);
}

// Every part directory of an n-task array, for its merge.
std::string PartDirs(const std::string& stage, int n) {
  std::string out;
  for (int k = 0; k < n; ++k) out += (k ? " \"" : "\"") + PartDir(stage, n, Str(k)) + "\"";
  return out;
}

// `qscope train` with every setting of `c` a flag; refuses settings no flag carries, so that the
// runs equal the ones `reproduce` makes (whose closing job checks run.json against the profile).
std::string TrainFlags(const RunConfig& c, int seeds, bool dataset_per_seed) {
  RunConfig expressible;
  expressible.algorithm = c.algorithm;
  expressible.iterations = c.iterations;
  expressible.dataset_seed = c.dataset_seed;
  expressible.dataset_size = c.dataset_size;
  expressible.horizon = c.horizon;
  expressible.gamma = c.gamma;
  expressible.warm_start = c.warm_start;
  expressible.model = c.model;
  expressible.fit.hidden = c.fit.hidden;
  expressible.fit.max_epochs = c.fit.max_epochs;
  expressible.fit.patience = c.fit.patience;
  expressible.eval_episodes = c.eval_episodes;
  expressible.eval_max_steps = c.eval_max_steps;
  expressible.eval_seed = c.eval_seed;
  const std::string missing = FirstDifferentSetting(expressible, c);
  if (!missing.empty())
    throw std::logic_error("the plan's train command has no flag for the setting " + missing);
  const std::string model = c.algorithm == Algorithm::kBsf && c.model != ModelVariant::kDelta64
                                ? std::string(" --model ") + ModelVariantName(c.model)
                                : "";
  return std::string("--algo ") + AlgorithmName(c.algorithm) + model + " --iterations " +
         Str(c.iterations) + " --seeds " + IndexRange(seeds) +
         (dataset_per_seed ? std::string(" --dataset-per-seed")
                           : " --dataset-seed " + std::to_string(c.dataset_seed)) +
         " --dataset-size " + Str(c.dataset_size) + " --horizon " + Str(c.horizon) + " --gamma " +
         ShortestDouble(c.gamma) + (c.warm_start ? " --warm-start" : "") + " --hidden " +
         Str(c.fit.hidden) + " --max-epochs " + Str(c.fit.max_epochs) + " --patience " +
         Str(c.fit.patience) + " --eval-episodes " + Str(c.eval_episodes) + " --eval-max-steps " +
         Str(c.eval_max_steps) + " --eval-seed " + std::to_string(c.eval_seed);
}

std::string ReproduceCommand(const Profile& p, const std::string& only) {
  return "\"$QSCOPE\" reproduce --profile " + p.name + " --out \"$OUT\" --threads \"$THREADS\"" +
         (only.empty() ? "" : " --only " + only);
}

// The job that completes each stage, for the stages after it: "merge-<stage>" of a sharded one,
// the stage's own job, or the closing job.
struct StageJobs {
  std::vector<PlanJob> jobs;
  std::vector<std::pair<std::string, std::string>> completion;  // stage -> job
  std::string Completion(const std::string& stage) const {
    for (const auto& [s, job] : completion)
      if (s == stage) return job;
    throw std::logic_error("stage " + stage + " is needed before it is planned");
  }
};

// The training task that trains `seed` (task t of a study is part t % n + 1, array id t % n).
int TaskOfSeed(int seed, int n) { return seed % n; }

void AddTrainJobs(const SlurmPlanOptions& o, const Stage& stage, StageJobs* plan) {
  const int n = std::min(stage.tasks, o.array_size);
  const RunConfig config = ProfileRunConfig(o.profile, stage.algorithm, stage.model, stage.variant);
  const std::string study = StudyName(stage.algorithm, stage.model, stage.variant);
  PlanJob train{stage.name,
                study + ": " + Str(stage.tasks) + " seed(s) x " + Str(config.iterations) +
                    " iterations in " + Str(n) + " task(s), each into its own part",
                n,
                {},
                {"part=" + PartDir(stage.name, n, "${SLURM_ARRAY_TASK_ID}"),
                 "\"$QSCOPE\" train " +
                     TrainFlags(config, stage.tasks, stage.variant == StudyVariant::kOwnDataset) +
                     " --shard auto --resume --threads \"$THREADS\" --run \"$part\""}};
  PlanJob merge{"merge-" + stage.name,
                "joins the parts of " + stage.name + " into DIR/runs/" + study,
                0,
                {{stage.name, -1}},
                {"\"$QSCOPE\" merge --out \"$OUT/runs/" + study + "\" " + PartDirs(stage.name, n)}};
  plan->jobs.push_back(train);
  plan->jobs.push_back(merge);
  plan->completion.push_back({stage.name, merge.name});
}

// Retraining reads seed 0 of the real-dyn study: it waits for the training task of that seed
// alone (not the merge), and each task copies that run into its part before refitting.
void AddRetrainJobs(const SlurmPlanOptions& o, const Stage& stage, const std::vector<Stage>& all,
                    StageJobs* plan) {
  const auto train = std::find_if(all.begin(), all.end(), [&](const Stage& s) {
    return s.kind == StageKind::kTrain && s.algorithm == stage.algorithm &&
           s.model == ModelVariant::kDelta64 && s.variant == StudyVariant::kDefault;
  });
  if (train == all.end()) throw std::logic_error("retrain stage without its training stage");
  const int train_n = std::min(train->tasks, o.array_size);
  const int n = std::min(stage.tasks, o.array_size);
  const std::vector<int> iterations = ProfileRetrainIterations(o.profile);
  std::string list;
  for (int i : iterations) list += (list.empty() ? "" : ",") + Str(i);
  const std::string trained =
      PartDir(train->name, train_n, Str(TaskOfSeed(0, train_n))) + "/" + SeedDirName(0);
  const std::string run_dir =
      "\"$OUT/runs/" + std::string(AlgorithmName(stage.algorithm)) + "/" + SeedDirName(0) + "\"";
  PlanJob retrain{
      stage.name,
      Str(static_cast<int>(iterations.size())) + " iterations x " + Str(o.profile.retrain_seeds) +
          " seeds of " + AlgorithmName(stage.algorithm) + " seed 0 refitted, in " + Str(n) +
          " task(s), each on its own copy of the run",
      n,
      {{train->name, TaskOfSeed(0, train_n)}},
      {"part=" + PartDir(stage.name, n, "${SLURM_ARRAY_TASK_ID}"),
       "# the part is a copy of the trained run (a merge of one part: atomic, without leftovers)",
       "[ -f \"$part/run.json\" ] || \"$QSCOPE\" merge --out \"$part\" \"" + trained + "\"",
       "\"$QSCOPE\" retrain --run \"$part\" --iterations " + list + " --seeds " +
           Str(o.profile.retrain_seeds) + " --shard auto --threads \"$THREADS\""}};
  PlanJob merge{"merge-" + stage.name,
                "joins the parts of " + stage.name + " into DIR/runs/" +
                    AlgorithmName(stage.algorithm) + "/" + SeedDirName(0) + "/retrain",
                0,
                {{stage.name, -1}, {plan->Completion(train->name), -1}},
                {"\"$QSCOPE\" merge --out " + run_dir + " " + PartDirs(stage.name, n)}};
  plan->jobs.push_back(retrain);
  plan->jobs.push_back(merge);
  plan->completion.push_back({stage.name, merge.name});
}

}  // namespace

// ---- PlanJobs ----

std::vector<PlanJob> PlanJobs(const SlurmPlanOptions& o) {
  CheckOptions(o);
  const std::vector<Stage> stages = ProfileStages(o.profile);
  StageJobs plan;
  std::vector<std::string> closing;          // light stages: run by the closing reproduce
  std::vector<std::string> unmerged_arrays;  // array jobs without a merge job after them
  for (const Stage& stage : stages) {
    if (stage.tasks < 1) {
      plan.completion.push_back({stage.name, ""});  // nothing to do, nothing to wait for
      continue;
    }
    switch (stage.kind) {
      case StageKind::kTrain:
        AddTrainJobs(o, stage, &plan);
        continue;
      case StageKind::kRetrain:
        AddRetrainJobs(o, stage, stages, &plan);
        continue;
      case StageKind::kModelError:
      case StageKind::kSensitivity: {
        // every task writes its own record files under OUT/claims: no parts, no merge
        PlanJob job{stage.name,
                    "reproduce --only " + stage.name + " in " +
                        Str(std::min(stage.tasks, o.array_size)) + " task(s)",
                    std::min(stage.tasks, o.array_size),
                    {},
                    {ReproduceCommand(o.profile, stage.name) + " --shard auto"}};
        for (const std::string& need : stage.needs) {
          const std::string after = plan.Completion(need);
          if (!after.empty()) job.after.push_back({after, -1});
        }
        plan.jobs.push_back(job);
        plan.completion.push_back({stage.name, job.name});
        unmerged_arrays.push_back(job.name);
        continue;
      }
      case StageKind::kSlices:
      case StageKind::kFigures:
      case StageKind::kResults:
        break;
    }
    if (stage.light) {
      closing.push_back(stage.name);
      plan.completion.push_back({stage.name, "reproduce"});
      continue;
    }
    PlanJob job{stage.name, "reproduce --only " + stage.name, 0, {}, {}};
    for (const std::string& need : stage.needs) {
      const std::string after = plan.Completion(need);
      if (!after.empty()) job.after.push_back({after, -1});
    }
    job.commands.push_back(ReproduceCommand(o.profile, stage.name));
    plan.jobs.push_back(job);
    plan.completion.push_back({stage.name, job.name});
  }
  std::string light;
  for (const std::string& s : closing) light += (light.empty() ? "" : ", ") + s;
  PlanJob final_job{"reproduce",
                    "finds every stage complete, then " + (light.empty() ? "checks" : light),
                    0,
                    {},
                    {ReproduceCommand(o.profile, "")}};
  // every merge and stage job, not only the last ones of each chain: a resubmission leaves out
  // the jobs done before, and the chains through them with them
  for (const PlanJob& job : plan.jobs)
    if (job.array == 0) final_job.after.push_back({job.name, -1});
  for (const std::string& job : unmerged_arrays) final_job.after.push_back({job, -1});
  plan.jobs.push_back(final_job);
  return plan.jobs;
}

namespace {

// ---- batch scripts ----

std::string DoneMarker(const PlanJob& job, const std::string& task) {
  return job.array > 0 ? "$PLAN/done/" + job.name + ".task_" + task + "_of_" + Str(job.array)
                       : "$PLAN/done/" + job.name;
}

std::string BatchScript(const SlurmPlanOptions& o, const PlanJob& job) {
  std::string s = "#!/bin/bash\n";
  const auto sbatch = [&s](const std::string& line) { s += "#SBATCH " + line + "\n"; };
  sbatch("--job-name=qscope-" + job.name);
  if (job.array > 0) {
    sbatch("--array=0-" + Str(job.array - 1));
    sbatch("--output=" + o.out_dir + "/slurm/logs/%x_%A_%a.out");
  } else {
    sbatch("--output=" + o.out_dir + "/slurm/logs/%x_%j.out");
  }
  sbatch("--open-mode=append");  // a requeued run's output follows the first run's
  sbatch("--requeue");
  sbatch("--kill-on-invalid-dep=yes");
  sbatch("--cpus-per-task=" + Str(o.cpus_per_task));
  if (!o.partition.empty()) sbatch("--partition=" + o.partition);
  if (!o.time.empty()) sbatch("--time=" + o.time);
  if (!o.account.empty()) sbatch("--account=" + o.account);
  if (!o.qos.empty()) sbatch("--qos=" + o.qos);
  if (!o.mem.empty()) sbatch("--mem=" + o.mem);
  for (const std::string& line : ExtraSbatchLines(o.extra_sbatch)) sbatch(line);
  s += "# qscope reproduce --profile " + o.profile.name + ", job " + job.name + ": " + job.what +
       ".\n";
  s += "# Written by `qscope reproduce --plan slurm`; submitted by submit.sh (which adds\n"
       "# --dependency). A requeued run resumes from what its part holds.\n";
  s += "set -euo pipefail\n";
  s += "QSCOPE=" + o.qscope + "\n";
  s += "OUT=" + o.out_dir + "\n";
  s += "PLAN=$OUT/slurm\n";
  s += "THREADS=${SLURM_CPUS_PER_TASK:-1}\n";
  const std::string label =
      "qscope-" + job.name + (job.array > 0 ? " task ${SLURM_ARRAY_TASK_ID}" : std::string());
  s += "START=$(date +%s.%N)\n";
  s += "echo \"" + label +
       ": job ${SLURM_JOB_ID:-local} on $(hostname), restart ${SLURM_RESTART_COUNT:-0}, $(date "
       "-u +%FT%TZ)\"\n";
  for (const std::string& line : job.commands) s += line + "\n";
  s += "mkdir -p \"$PLAN/done\"\n";
  s += "touch \"" + DoneMarker(job, "${SLURM_ARRAY_TASK_ID}") + "\"\n";
  s +=
      "echo \"" + label +
      ": done in $(awk -v t0=\"$START\" -v t1=\"$(date +%s.%N)\" 'BEGIN { printf \"%.1f\", t1 - t0 "
      "}') s\"\n";
  return s;
}

// ---- submit.sh ----

// What submit.sh does before its `plan` lines (one per job).
const char* const kSubmitFunctions = R"sh(set -euo pipefail
cd "$PLAN"
mkdir -p logs done  # sbatch fails a job whose --output directory does not exist
mode=slurm
if [ "${1:-}" = --local ]; then mode=local; fi
declare -A ID=() TASKS=() PREV=()
if [ "$mode" = slurm ] && [ -f jobs.txt ]; then
  while read -r name id; do PREV[$name]=$id; done <jobs.txt
fi
: >jobs.txt.new
# jobs.txt: this submission's ids, and the previous ones of jobs not reached (if it stops early)
save_ids() {
  local name
  for name in "${!PREV[@]}"; do
    grep -q "^$name " jobs.txt.new || echo "$name ${PREV[$name]}" >>jobs.txt.new
  done
  mv jobs.txt.new jobs.txt
}
if [ "$mode" = slurm ]; then trap save_ids EXIT; fi

# done marker of task $3 of job $1 with $2 array tasks (0: a single job)
marker() {
  if [ "$2" -eq 0 ]; then echo "done/$1"; else echo "done/$1.task_$3_of_$2"; fi
}
# task ids 0 .. n-1 of job $1 ($2 tasks) without a done marker ("-" for a single job)
not_done() {
  local k
  if [ "$2" -eq 0 ]; then
    if [ ! -e "done/$1" ]; then echo -; fi
    return
  fi
  for ((k = 0; k < $2; k++)); do
    if [ ! -e "$(marker "$1" "$2" "$k")" ]; then echo "$k"; fi
  done
}
# tasks of job id $1 still queued (their array task ids; N/A for a single job)
queued() {
  squeue --noheader --array --format=%K --jobs="$1" 2>/dev/null | sort -u || true
}
# runs job $1 ($2 tasks: the ones not done) here, with the variables Slurm would set
run_here() {
  local name=$1 n=$2 k log
  shift 2
  if [ "$n" -eq 0 ]; then
    log=logs/qscope-${name}_local.out
    echo "$name: running here"
    bash "$name.sbatch" >"$log" 2>&1 || { echo "$name failed: see $PLAN/$log" >&2; exit 1; }
    return
  fi
  for k in "$@"; do
    log=logs/qscope-${name}_local_$k.out
    echo "$name task $k: running here"
    SLURM_ARRAY_JOB_ID=local SLURM_ARRAY_TASK_ID=$k SLURM_ARRAY_TASK_MIN=0 \
      SLURM_ARRAY_TASK_MAX=$((n - 1)) SLURM_ARRAY_TASK_COUNT=$n SLURM_ARRAY_TASK_STEP=1 \
      bash "$name.sbatch" >"$log" 2>&1 || { echo "$name task $k failed: see $PLAN/$log" >&2; exit 1; }
  done
}

# plan NAME TASKS AFTER...: submits job NAME (TASKS array tasks, 0 = a single job) to start
# after AFTER: JOB (all its tasks) or JOB:K (its task K)
plan() {
  local name=$1 n=$2 deps="" a j t k todo
  shift 2
  TASKS[$name]=$n
  todo=$(not_done "$name" "$n")
  if [ -z "$todo" ]; then
    ID[$name]=""
    echo "$name: done before, not submitted"
    return
  fi
  if [ "$mode" = local ]; then
    # shellcheck disable=SC2086
    run_here "$name" "$n" $todo
    ID[$name]=local
    return
  fi
  for a in "$@"; do
    j=${a%%:*}
    t=all
    if [ "$a" != "$j" ]; then t=${a#*:}; fi
    if [ -z "${ID[$j]}" ]; then continue; fi  # done before: nothing to wait for
    if [ "${TASKS[$j]}" -eq 0 ]; then
      deps+=":${ID[$j]}"
    else
      # the tasks by name, not the array: afterok on a requeued task holds again; tasks done
      # before are left out (a finished job may be gone from slurmctld's memory)
      for k in $(not_done "$j" "${TASKS[$j]}"); do
        if [ "$t" = all ] || [ "$t" = "$k" ]; then deps+=":${ID[$j]}_$k"; fi
      done
    fi
  done
  local prev=${PREV[$name]:-} q=""
  if [ -n "$prev" ]; then q=$(queued "$prev"); fi
  if [ -n "$q" ]; then
    # still queued from the previous submission: wait on it, unless some of its unfinished
    # tasks are not queued (they would never run)
    if [ "$n" -gt 0 ]; then
      for k in $todo; do
        if ! grep -qx "$k" <<<"$q"; then
          echo "$name ($prev): task $k is neither done nor queued while other tasks are;" \
            "requeue it (scontrol requeue ${prev}_$k) or let the others end, then run" \
            "$0 again" >&2
          exit 1
        fi
      done
    fi
    ID[$name]=$prev
    echo "$name $prev" >>jobs.txt.new
    echo "$name: $prev (still queued from the previous submission)"
    return
  fi
  local id
  id=$(sbatch --parsable ${deps:+--dependency=afterok$deps} "$name.sbatch" | cut -d';' -f1)
  if [ -z "$id" ]; then
    echo "sbatch of $name.sbatch printed no job id" >&2
    exit 1
  fi
  ID[$name]=$id
  echo "$name $id" >>jobs.txt.new
  echo "$name: $id"
}

)sh";

std::string SubmitScript(const SlurmPlanOptions& o, const std::vector<PlanJob>& jobs) {
  std::string s = "#!/usr/bin/env bash\n# Submits the Slurm plan of `qscope reproduce --profile " +
                  o.profile.name + "` for " + o.out_dir + ":\n";
  for (const PlanJob& job : jobs) {
    s += "#   " + job.name + (job.array > 0 ? " (array of " + Str(job.array) + ")" : "") + ": " +
         job.what + "\n";
  }
  s +=
      R"sh(# Each job waits (--dependency=afterok, naming the array tasks) for the jobs whose output
# it reads; one that fails cancels what waits for it (--kill-on-invalid-dep=yes).
# Prints "<job>: <id>" per job and records them in jobs.txt. Run it again after a failure or a
# cancelled task: jobs whose done/ markers are all there are not submitted again, jobs still
# queued from the previous submission are waited on, the rest are submitted again and resume
# from their parts. `submit.sh --local` runs the jobs here instead, one after another, with the
# job-array variables Slurm would set (to try a plan without a cluster).
)sh";
  s += "PLAN=" + o.out_dir + "/slurm\n";
  s += kSubmitFunctions;
  for (const PlanJob& job : jobs) {
    s += "plan " + job.name + " " + Str(job.array);
    for (const PlanJob::After& a : job.after)
      s += " " + a.job + (a.task >= 0 ? ":" + Str(a.task) : "");
    s += "\n";
  }
  s += "if [ \"$mode\" = local ]; then\n  echo \"all jobs ran here; see " + o.out_dir +
       "/results.md\"\nelse\n  echo \"submitted; when the reproduce job has ended: " + o.out_dir +
       "/results.md (logs in $PLAN/logs)\"\nfi\n";
  return s;
}

void MakeExecutable(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add, ec);
  if (ec) throw StoreError(path + ": cannot make executable: " + ec.message());
}

}  // namespace

// ---- WriteSlurmPlan ----

std::vector<std::string> WriteSlurmPlan(const SlurmPlanOptions& options) {
  const std::vector<PlanJob> jobs = PlanJobs(options);
  const std::string dir = options.out_dir + "/slurm";
  MakeDirectories(dir + "/logs");
  std::vector<std::string> written;
  for (const PlanJob& job : jobs) {
    const std::string path = dir + "/" + job.name + ".sbatch";
    WriteFileAtomic(path, BatchScript(options, job));
    written.push_back(path);
  }
  const std::string submit = dir + "/submit.sh";
  WriteFileAtomic(submit, SubmitScript(options, jobs));
  MakeExecutable(submit);
  written.push_back(submit);
  return written;
}

}  // namespace qscope::figures
