// The training loop: open or create the runs, fit the models (BSF-NFQ), then per iteration
// every run's targets, all runs' fits in one lockstep call (FitMlps, threads over nets), each
// net evaluated and its iteration written as soon as its fit finishes. One run is the case
// N = 1; a run's numbers never depend on the runs beside it or on the thread count.
//
// Section index: opening the runs | the transition models | one round | the lockstep loop |
// TrainRun | studies
#include "experiment/train.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "core/dataset.h"
#include "core/lockstep_fit.h"
#include "core/model.h"
#include "core/nfq.h"
#include "core/parallel.h"
#include "experiment/fit_eval.h"
#include "store/atomic_file.h"

namespace qscope::experiment {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

void Log(const TrainOptions& o, const std::string& line) {
  if (o.log) o.log(line);
}

// ---- opening the runs ----

RunDirectory OpenOrCreate(const std::string& dir, const RunConfig* wanted, bool resume) {
  if (RunDirectory::Exists(dir)) {
    if (!resume) throw RequestError(RequestError::Reason::kRunExists, dir, "");
    RunDirectory existing(dir);
    // the numbers are fixed by run.json; a conflicting request is an error, not a silent change
    const std::string diff = wanted ? FirstDifferentSetting(existing.config(), *wanted) : "";
    if (!diff.empty()) throw RequestError(RequestError::Reason::kSettingDiffers, dir, diff);
    return existing;
  }
  if (!wanted) throw RequestError(RequestError::Reason::kNothingToResume, dir, "");
  try {
    MakeDirectories(dir);
    CheckWritable(dir + "/run.json");
  } catch (const StoreError& e) {
    throw RequestError(RequestError::Reason::kNotWritable, dir, e.what());
  }
  return RunDirectory::Create(dir, *wanted,
                              CollectRandomDataset(wanted->dataset_size, wanted->dataset_seed));
}

// ---- the transition models ----

// BSF-NFQ's model: read when the run has one, else fitted once and saved.
// `threads` are the model fit's own (its sub-models in one FitMlps call).
TransitionModel ReadOrFitModel(const RunDirectory& run, const TransitionDataset& dataset,
                               const std::string& label, int threads, std::string* log_line) {
  if (run.HasModel()) return run.ReadModel();
  const auto t0 = Clock::now();
  std::vector<FitResult> fits;
  const TransitionModel model =
      FitTransitionModel(dataset, run.config().fit, ModelFitSeed(run.config().seed), &fits,
                         run.config().model, threads);
  run.WriteModel(model, fits);
  *log_line = Printf(
      "%s: transition model %s fitted (epochs %d/%d/%d/%d, val %.2e/%.2e/%.2e/%.2e%s) in %.1fs",
      label.c_str(), ModelVariantName(model.variant), fits[0].epochs, fits[1].epochs,
      fits[2].epochs, fits[3].epochs, fits[0].best_val, fits[1].best_val, fits[2].best_val,
      fits[3].best_val, fits.size() > 4 ? Printf(", reward %.2e", fits[4].best_val).c_str() : "",
      SecondsSince(t0));
  return model;
}

// ---- one round ----

std::string IterationLine(const std::string& label, const IterationRecord& r, int iterations,
                          double seconds_left) {
  return Printf(
      "%s: iteration %d/%d  targets %.1fs  fit %d epochs%s (val %.3g) %.1fs  eval mean %.1f, "
      "%.1f%% full%s %.1fs  | %s left",
      label.c_str(), r.iteration, iterations - 1, r.seconds_targets, r.fit.epochs,
      r.fit.hit_cap ? " (HIT CAP)" : "", r.fit.best_val, r.seconds_fit, r.eval.mean_return,
      100 * r.eval.fraction_full, r.eval.successful ? " SUCCESS" : "", r.seconds_eval,
      FormatDuration(seconds_left).c_str());
}

// One run of a lockstep group and where it stands.
struct RunSlot {
  explicit RunSlot(RunDirectory r) : run(std::move(r)) {}
  RunDirectory run;
  std::string label;
  TransitionDataset dataset;
  Eigen::MatrixXf q_inputs;  // QNetInputs(dataset)
  TransitionModel model;     // BSF-NFQ only
  QNetWeights prev;          // Q_{next - 1}
  int next = 0;              // the iteration to run next
  int ran = 0;               // iterations run by this call
  int last_epochs = 0;       // of the previous fit: the longest fits are handed out first
  Clock::time_point start;
  // this round
  IterationRecord record;
  std::vector<float> targets32;
  Mlp init;
};

// Iteration `next` of each slot: targets (each on all threads), then every fit in one
// FitMlps call, each net evaluated and written on the thread that fitted it.
void RunRound(const std::vector<RunSlot*>& slots, const TrainOptions& o) {
  for (RunSlot* s : slots) {
    const RunConfig& c = s->run.config();
    const auto t0 = Clock::now();
    TargetOptions to;
    to.algorithm = c.algorithm;
    to.horizon = c.horizon;
    to.gamma = c.gamma;
    to.num_threads = o.num_threads;
    s->record = IterationRecord{};
    s->record.iteration = s->next;
    s->record.targets = ComputeTargets(s->dataset, s->next == 0 ? nullptr : &s->prev,
                                       c.algorithm == Algorithm::kBsf ? &s->model : nullptr, to);
    s->record.seconds_targets = SecondsSince(t0);
    s->targets32 = FitTargets(s->record.targets);
  }
  std::vector<RunSlot*> order = slots;
  std::stable_sort(order.begin(), order.end(), [](const RunSlot* a, const RunSlot* b) {
    return a->last_epochs > b->last_epochs;
  });
  // FitMlps shares one input matrix: one call per distinct data set (each run has its own
  // copy; runs made with the same data set seed and size share one call)
  std::vector<std::vector<RunSlot*>> groups;
  for (RunSlot* s : order) {
    auto same = [&](const std::vector<RunSlot*>& g) { return g[0]->q_inputs == s->q_inputs; };
    auto it = std::find_if(groups.begin(), groups.end(), same);
    if (it == groups.end()) {
      groups.push_back({s});
    } else {
      it->push_back(s);
    }
  }
  std::mutex mutex;  // writes, log, laps
  std::map<std::thread::id, Clock::time_point> lap;
  for (const std::vector<RunSlot*>& group : groups) {
    std::vector<FitJob> jobs;
    for (RunSlot* s : group) {
      const RunConfig& c = s->run.config();
      const bool warm = c.warm_start && s->next > 0;
      if (warm) s->init = Mlp::FromQNetWeights(s->prev);
      jobs.push_back(FitJob{s->targets32,
                            {},
                            RunFitOptions(c, IterationFitSeed(c.seed, s->next)),
                            warm ? &s->init : nullptr});
    }
    const auto fits_start = Clock::now();
    const int eval_threads = jobs.size() == 1 ? o.num_threads : 1;
    FitMlps(group[0]->q_inputs, jobs, o.num_threads, [&](size_t k, const FitResult& fit) {
      RunSlot* s = group[k];
      IterationRecord& r = s->record;
      {
        std::lock_guard<std::mutex> lock(mutex);
        auto [it, fresh] = lap.try_emplace(std::this_thread::get_id(), fits_start);
        r.seconds_fit = SecondsSince(it->second);
      }
      r.fit = ToFitRecord(fit, jobs[k].options.seed);
      const auto t1 = Clock::now();
      r.eval = EvaluateRunPolicy(s->run.config(), r.fit.net, eval_threads);
      r.seconds_eval = SecondsSince(t1);
      std::lock_guard<std::mutex> lock(mutex);
      s->run.WriteIteration(r);
      s->run.WriteMetrics();
      s->prev = r.fit.net;
      s->last_epochs = r.fit.epochs;
      ++s->ran;
      ++s->next;
      const int iterations = s->run.config().iterations;
      Log(o, IterationLine(s->label, r, iterations,
                           SecondsSince(s->start) / s->ran * (iterations - s->next)));
      lap[std::this_thread::get_id()] = Clock::now();
    });
  }
}

TrainResult Summarize(const RunDirectory& run) {
  TrainResult t;
  t.dir = run.path();
  t.complete = run.CountCompleteIterations();
  t.iterations = run.config().iterations;
  for (int i = 0; i < t.complete; ++i) t.successful += run.ReadIteration(i, false).eval.successful;
  return t;
}

// ---- the lockstep loop ----

struct RunSpec {
  std::string dir;
  const RunConfig* wanted;
  std::string label;  // empty: the algorithm's name
};

// Opens (or creates) every run, fits the missing models (runs over threads), then advances
// all runs one iteration per round until each is complete (or ran stop_after iterations).
std::vector<TrainResult> TrainLockstep(const std::vector<RunSpec>& specs,
                                       const TrainOptions& options) {
  std::vector<std::unique_ptr<RunSlot>> slots;
  for (const RunSpec& spec : specs) {
    auto s = std::make_unique<RunSlot>(OpenOrCreate(spec.dir, spec.wanted, options.resume));
    const RunConfig& c = s->run.config();
    s->label = spec.label.empty() ? AlgorithmName(c.algorithm) : spec.label;
    s->dataset = s->run.ReadDataset();
    s->q_inputs = QNetInputs(s->dataset);
    s->next = s->run.CountCompleteIterations();
    if (s->next > 0) {
      const IterationRecord last = s->run.ReadIteration(s->next - 1, false);
      s->prev = last.fit.net;
      s->last_epochs = last.fit.epochs;
      if (s->next < c.iterations)
        Log(options, Printf("%s: resuming after iteration %d", s->label.c_str(), s->next - 1));
    }
    slots.push_back(std::move(s));
  }
  std::vector<RunSlot*> bsf;
  for (auto& s : slots) {
    if (s->run.config().algorithm == Algorithm::kBsf) bsf.push_back(s.get());
  }
  std::mutex log_mutex;
  // several models: one per thread; a single one: its sub-models over the threads
  const int model_threads = bsf.size() == 1 ? options.num_threads : 1;
  ParallelFor(static_cast<int>(bsf.size()), options.num_threads, [&](int k) {
    std::string line;
    bsf[k]->model =
        ReadOrFitModel(bsf[k]->run, bsf[k]->dataset, bsf[k]->label, model_threads, &line);
    std::lock_guard<std::mutex> lock(log_mutex);
    if (!line.empty()) Log(options, line);
  });
  const auto start = Clock::now();
  for (auto& s : slots) s->start = start;
  for (;;) {
    std::vector<RunSlot*> active;
    for (auto& s : slots) {
      const bool capped = options.stop_after > 0 && s->ran >= options.stop_after;
      if (!capped && s->next < s->run.config().iterations) active.push_back(s.get());
    }
    if (active.empty()) break;
    RunRound(active, options);
  }
  std::vector<TrainResult> results;
  for (auto& s : slots) results.push_back(Summarize(s->run));
  return results;
}

}  // namespace

// ---- TrainRun ----

TrainResult TrainRun(const std::string& dir, const RunConfig* wanted, const TrainOptions& options) {
  return TrainLockstep({RunSpec{dir, wanted, options.label}}, options).front();
}

// ---- studies ----

std::vector<std::vector<TrainResult>> TrainStudies(const std::vector<StudyRequest>& requests,
                                                   const TrainOptions& options) {
  std::vector<RunConfig> configs;  // stable storage for RunSpec::wanted
  std::vector<size_t> owner;       // request of each run
  for (size_t q = 0; q < requests.size(); ++q) {
    for (int t : ShardTasks(static_cast<int>(requests[q].seeds.size()), requests[q].shard)) {
      configs.push_back(requests[q].config);
      configs.back().seed = static_cast<uint64_t>(requests[q].seeds[t]);
      if (requests[q].dataset_per_seed) configs.back().dataset_seed = configs.back().seed + 1;
      owner.push_back(q);
    }
  }
  std::vector<RunSpec> specs;
  for (size_t k = 0; k < configs.size(); ++k) {
    const int seed = static_cast<int>(configs[k].seed);
    specs.push_back(
        {requests[owner[k]].dir + "/" + SeedDirName(seed), &configs[k],
         std::string(AlgorithmName(configs[k].algorithm)) + " seed " + std::to_string(seed)});
  }
  const std::vector<TrainResult> runs = TrainLockstep(specs, options);
  std::vector<std::vector<TrainResult>> results(requests.size());
  for (size_t k = 0; k < runs.size(); ++k) results[owner[k]].push_back(runs[k]);
  for (const StudyRequest& r : requests) WriteStudyCsv(r.dir);
  return results;
}

std::vector<TrainResult> TrainStudy(const StudyRequest& request, const TrainOptions& options) {
  return TrainStudies({request}, options).front();
}

}  // namespace qscope::experiment
