// `qscope reproduce` in stages (ProfileStages), each resumable on its own: train (a study per
// algorithm), retrain (Fig. 2), slices (Fig. 3, 4, cached), figures (PNG + SVG + CSV), results.md.
//
// Section index: profiles | stages | the pipeline's context | stage 1: train | stage 2: retrain |
// the slice cache | stage 3: slices | stage 4: figures | stage 5: results | Reproduce
#include "figures/reproduce.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "core/cpu_time.h"
#include "core/nfq.h"
#include "core/policy.h"
#include "core/slice.h"
#include "core/slice_analysis.h"
#include "core/version.h"
#include "experiment/policy_spec.h"
#include "experiment/retrain.h"
#include "experiment/train.h"
#include "figures/claims_report.h"
#include "figures/figure_render.h"
#include "figures/paper_figures.h"
#include "render/frame_driver.h"
#include "store/atomic_file.h"
#include "store/npy.h"
#include "store/run_dir.h"

namespace qscope::figures {

// ---- profiles ----

std::vector<std::string> ProfileNames() {
  return {"quick", "paper", "claims", "claims-small", "small", "tiny", "claims-tiny"};
}

namespace {

// The claims' own sizes on top of a profile's (README "The paper's claims").
void SetClaims(Profile* p, int real_seeds, int model_error_every, int sensitivity_iterations,
               int sensitivity_seeds, int resamples) {
  p->claims = true;
  p->claims_real_seeds = real_seeds;
  p->model_error_every = model_error_every;
  p->sensitivity_iterations = sensitivity_iterations;
  p->sensitivity_seeds = sensitivity_seeds;
  p->bootstrap_resamples = resamples;
}

}  // namespace

bool FindProfile(const std::string& name, Profile* out) {
  Profile p;
  p.name = name;
  if (name == "paper") {
    // the defaults are the paper's sizes
  } else if (name == "quick") {
    p.iterations = 12;
    p.seeds = 1;
    p.retrain_first = 1;
    p.retrain_last = 6;
    p.retrain_seeds = 10;
    p.epsilon_points = 2000;
    p.epsilon_samples = 20;
    p.magnify_points = 4000;
    // a small version of the claims: the two other model variants' runs, the model errors,
    // 2 iterations x 6 stopping settings x 3 seeds of retraining
    SetClaims(&p, 1, 6, 2, 3, 2000);
  } else if (name == "claims") {
    // the claims at the sizes the paper's statements need: 5 seeds of every algorithm and
    // model variant, 10 real-dyn seeds, 4 iterations x 6 settings x 100 seeds
    p.seeds = 5;
    SetClaims(&p, 10, 10, 4, 100, 10000);
  } else if (name == "claims-small") {
    // what fits in about an hour of a shared 2-core machine: 30 iterations, 3 seeds
    p.iterations = 30;
    p.seeds = 3;
    p.dataset_size = 10000;
    p.horizon = 500;
    p.eval_episodes = 200;
    p.eval_max_steps = 2000;
    p.retrain_first = 1;
    p.retrain_last = 12;
    p.retrain_seeds = 8;
    p.slice_points = 2000;
    p.epsilon_points = 500;
    p.epsilon_samples = 10;
    p.magnify_points = 1000;
    p.figure_width = 600;
    p.figure_height = 380;
    SetClaims(&p, 5, 5, 4, 10, 5000);
  } else if (name == "small") {
    // the cluster test's: two seeds (arrays of two tasks), training tasks of a few seconds
    // (long enough that the test can requeue one while it runs)
    p.iterations = 20;
    p.seeds = 2;
    p.dataset_size = 6000;
    p.horizon = 200;
    p.eval_episodes = 100;
    p.eval_max_steps = 1000;
    p.max_epochs = 600;
    p.retrain_first = 1;
    p.retrain_last = 6;
    p.retrain_seeds = 2;
    p.slice_points = 1000;
    p.epsilon_points = 200;
    p.epsilon_samples = 5;
    p.magnify_points = 500;
    p.figure_width = 400;
    p.figure_height = 260;
  } else if (name == "tiny") {
    p.iterations = 3;
    p.seeds = 1;
    p.dataset_size = 2000;
    p.horizon = 100;
    p.eval_episodes = 20;
    p.eval_max_steps = 200;
    p.max_epochs = 20;
    p.retrain_first = 1;
    p.retrain_last = 2;
    p.retrain_seeds = 2;
    p.slice_points = 400;
    p.epsilon_points = 100;
    p.epsilon_samples = 3;
    p.magnify_points = 200;
    p.figure_width = 400;
    p.figure_height = 260;
  } else if (name == "claims-tiny") {
    // the test suite's claims pipeline: tiny's sizes with every claims stage
    FindProfile("tiny", &p);
    p.name = name;
    p.seeds = 2;
    SetClaims(&p, 2, 1, 2, 2, 200);
  } else {
    return false;
  }
  *out = p;
  return true;
}

namespace {

const Algorithm kAlgorithms[] = {Algorithm::kNfq, Algorithm::kBsf, Algorithm::kBsfRealDyn};
// the BSF-NFQ models trained beside delta64 when a profile has the claims
const ModelVariant kClaimsModels[] = {ModelVariant::kPaper, ModelVariant::kDelta64Reward};

std::string TrainStageName(Algorithm a) { return std::string("train-") + AlgorithmName(a); }

}  // namespace

// ---- stages ----

std::vector<Stage> ProfileStages(const Profile& p) {
  std::vector<Stage> stages;
  for (Algorithm a : kAlgorithms) {
    stages.push_back({TrainStageName(a),
                      StageKind::kTrain,
                      a,
                      ModelVariant::kDelta64,
                      ProfileSeeds(p, a),
                      {},
                      false});
  }
  std::vector<std::string> bsf_studies = {TrainStageName(Algorithm::kBsf)};
  if (p.claims) {
    for (ModelVariant m : kClaimsModels) {
      const std::string name = "train-" + StudyName(Algorithm::kBsf, m);
      stages.push_back({name, StageKind::kTrain, Algorithm::kBsf, m, p.seeds, {}, false});
      bsf_studies.push_back(name);
    }
  }
  if (p.claims) {  // claim 4's checks of what the paper leaves open
    for (StudyVariant v : {StudyVariant::kWarmStart, StudyVariant::kOwnDataset}) {
      stages.push_back({"train-" + StudyName(Algorithm::kBsfRealDyn, ModelVariant::kDelta64, v),
                        StageKind::kTrain,
                        Algorithm::kBsfRealDyn,
                        ModelVariant::kDelta64,
                        ProfileSeeds(p, Algorithm::kBsfRealDyn, v),
                        {},
                        false,
                        v});
    }
  }
  const int retrains = static_cast<int>(ProfileRetrainIterations(p).size()) * p.retrain_seeds;
  const std::string real = TrainStageName(Algorithm::kBsfRealDyn);
  const ModelVariant d64 = ModelVariant::kDelta64;
  stages.push_back(
      {"retrain", StageKind::kRetrain, Algorithm::kBsfRealDyn, d64, retrains, {real}, false});
  // the slices read only the real-dyn run: on a cluster they run beside the retraining
  stages.push_back({"slices", StageKind::kSlices, Algorithm::kBsfRealDyn, d64, 1, {real}, false});
  if (p.claims) {
    stages.push_back({"model-error", StageKind::kModelError, Algorithm::kBsf, d64,
                      ModelErrorTasks(p), bsf_studies, false});
    const int sensitivity =
        p.sensitivity_iterations *
        static_cast<int>(p.sensitivity_patience.size() * p.sensitivity_caps.size()) *
        p.sensitivity_seeds;
    stages.push_back({"sensitivity",
                      StageKind::kSensitivity,
                      Algorithm::kBsfRealDyn,
                      d64,
                      sensitivity,
                      {real},
                      false});
  }
  std::vector<std::string> all;
  for (const Stage& s : stages) all.push_back(s.name);
  stages.push_back({"figures", StageKind::kFigures, Algorithm::kBsfRealDyn, d64, 1, all, true});
  all.push_back("figures");
  stages.push_back({"results", StageKind::kResults, Algorithm::kBsfRealDyn, d64, 1, all, true});
  return stages;
}

RunConfig ProfileRunConfig(const Profile& p, Algorithm algorithm, ModelVariant model,
                           StudyVariant variant) {
  RunConfig c;
  c.warm_start = variant == StudyVariant::kWarmStart;
  c.algorithm = algorithm;
  c.model = model;
  c.iterations = p.iterations;
  c.dataset_size = p.dataset_size;
  c.horizon = p.horizon;
  c.eval_episodes = p.eval_episodes;
  c.eval_max_steps = p.eval_max_steps;
  c.fit.max_epochs = p.max_epochs;
  return c;
}

// Fig. 2: the real-dyn run's iterations retrain_first .. retrain_last (at most the last one).
std::vector<int> ProfileRetrainIterations(const Profile& p) {
  std::vector<int> out;
  for (int i = p.retrain_first; i <= std::min(p.retrain_last, p.iterations - 1); ++i)
    out.push_back(i);
  return out;
}

int ProfileSeeds(const Profile& p, Algorithm a, StudyVariant variant) {
  if (variant != StudyVariant::kDefault) return p.seeds;
  return a == Algorithm::kBsfRealDyn && p.claims ? std::max(p.seeds, p.claims_real_seeds) : p.seeds;
}

std::string StudyName(Algorithm a, ModelVariant model, StudyVariant variant) {
  std::string name = AlgorithmName(a);
  if (a == Algorithm::kBsf && model != ModelVariant::kDelta64)
    name += std::string("-") + ModelVariantName(model);
  if (variant == StudyVariant::kWarmStart) name += "-warm-start";
  if (variant == StudyVariant::kOwnDataset) name += "-own-dataset";
  return name;
}

std::string StudyDir(const std::string& out_dir, Algorithm a, ModelVariant model,
                     StudyVariant variant) {
  return out_dir + "/runs/" + StudyName(a, model, variant);
}

std::string SeedRunDir(const std::string& out_dir, Algorithm a, int seed, ModelVariant model,
                       StudyVariant variant) {
  return StudyDir(out_dir, a, model, variant) + "/" + SeedDirName(seed);
}

namespace {
const char* const kAlgorithmTitles[] = {"(a) NFQ", "(b) BSF-NFQ", "(c) BSF-NFQ-real-dyn"};
constexpr double kJumpThreshold = 1.0;  // Q units; a jump larger than this is listed
constexpr double kFig3Epsilon = 0.05;   // Fig. 3 (c)

// ---- the pipeline's context ----

// The options every stage reads, and where things go under DIR.
struct Pipeline {
  const ReproduceOptions& options;
  const Profile& profile = options.profile;

  void Log(const std::string& line) const {
    if (options.log) options.log("reproduce: " + line);
  }
  std::string StudyDir(Algorithm a) const { return figures::StudyDir(options.out_dir, a); }
  std::string SeedDir(Algorithm a, int seed) const { return SeedRunDir(options.out_dir, a, seed); }
};

// ---- stage 1: train ----

// The selected studies (seeds 0 .. tasks - 1 each), resumed where they stopped, in one lockstep
// group: every run's fits of a round in one FitMlps call, so both cores stay busy.
void TrainStages(const Pipeline& ctx, const std::vector<Stage>& train_stages) {
  experiment::TrainOptions train;
  train.resume = true;
  train.num_threads = ctx.options.threads;
  train.log = ctx.options.log;
  std::vector<experiment::StudyRequest> studies;
  for (const Stage& stage : train_stages) {
    experiment::StudyRequest study;
    study.dir = StudyDir(ctx.options.out_dir, stage.algorithm, stage.model, stage.variant);
    study.config = ProfileRunConfig(ctx.profile, stage.algorithm, stage.model, stage.variant);
    study.dataset_per_seed = stage.variant == StudyVariant::kOwnDataset;
    for (int seed = 0; seed < stage.tasks; ++seed) study.seeds.push_back(seed);
    ctx.Log("train " + study.dir + ": " + std::to_string(ctx.profile.iterations) +
            " iterations x " + std::to_string(stage.tasks) + " seed(s)");
    studies.push_back(std::move(study));
  }
  experiment::TrainStudies(studies, train);
}

// ---- stage 2: retrain ----

// Fig. 2: the real-dyn run's iterations (ProfileRetrainIterations), retrain_seeds each.
void RetrainStage(const Pipeline& ctx) {
  const Profile& p = ctx.profile;
  experiment::RetrainRequest request;
  request.iterations = ProfileRetrainIterations(p);
  request.seeds = p.retrain_seeds;
  experiment::JobControl control;
  control.num_threads = ctx.options.threads;
  control.log = ctx.options.log;
  const RunDirectory run(ctx.SeedDir(Algorithm::kBsfRealDyn, 0));
  ctx.Log("retrain " + run.path() + ": " + std::to_string(request.iterations.size()) +
          " iterations x " + std::to_string(p.retrain_seeds) + " seeds");
  experiment::Retrain(run, request, control);
}

// ---- the slice cache ----

// A computed slice on disk: DIR/data/<name>.npy, columns x, q_left, q_right, sem_left,
// sem_right, plus <name>.json with the parameters; reused when the parameters match.
struct CachedSlice {
  std::vector<double> x;
  QValues q;
};

// False when there is no entry for `stamp`; a damaged entry is recomputed, not trusted, and
// `why` says what was wrong with it.
bool LoadCachedSlice(const std::string& base, const nlohmann::json& stamp, CachedSlice* out,
                     std::string* why) {
  if (!PathExists(base + ".json") || !PathExists(base + ".npy")) return false;
  try {
    if (nlohmann::json::parse(ReadFile(base + ".json")) != stamp) return false;
    std::vector<int64_t> shape;
    const auto v = ReadNpyChecked<double>(base + ".npy", {-1, 5}, &shape);
    const size_t n = static_cast<size_t>(shape[0]);
    out->x.resize(n);
    QValues& q = out->q;
    q.q_left.resize(n), q.q_right.resize(n), q.sem_left.resize(n), q.sem_right.resize(n);
    for (size_t i = 0; i < n; ++i) {
      out->x[i] = v[5 * i], q.q_left[i] = v[5 * i + 1], q.q_right[i] = v[5 * i + 2];
      q.sem_left[i] = v[5 * i + 3], q.sem_right[i] = v[5 * i + 4];
    }
    q.samples = stamp.value("samples", 1);
    return true;
  } catch (const std::exception& e) {
    *why = e.what();
    return false;
  }
}

void SaveCachedSlice(const std::string& base, const nlohmann::json& stamp, const CachedSlice& s) {
  std::vector<double> v;
  v.reserve(s.x.size() * 5);
  for (size_t i = 0; i < s.x.size(); ++i) {
    v.insert(v.end(), {s.x[i], s.q.q_left[i], s.q.q_right[i], s.q.sem_left[i], s.q.sem_right[i]});
  }
  WriteNpy(base + ".npy", MakeNpy(v, {static_cast<int64_t>(s.x.size()), 5}));
  WriteFileAtomic(base + ".json", stamp.dump(2) + "\n");
}

// One theta slice to compute: its file name, policy (and the policy's id in the stamp), range.
struct ThetaSliceJob {
  std::string name;
  const Policy* policy;
  std::string policy_id;  // e.g. "greedy:bsf-real/seed_0000/7"
  double lo, hi;
  int points;
  int samples = 1;  // rollouts per point and action for stochastic policies
};

// True Q-values along theta (x = x_dot = theta_dot = 0), cached under DIR/data.
CachedSlice ThetaSlice(const Pipeline& ctx, const ThetaSliceJob& job) {
  const nlohmann::json stamp = {{"policy", job.policy_id},
                                {"lo", job.lo},
                                {"hi", job.hi},
                                {"points", job.points},
                                {"samples", job.policy->IsStochastic() ? job.samples : 1},
                                {"horizon", ctx.profile.horizon},
                                {"gamma", 0.99},
                                {"seed", 0}};
  const std::string base = ctx.options.out_dir + "/data/" + job.name;
  CachedSlice s;
  std::string damaged;
  if (LoadCachedSlice(base, stamp, &s, &damaged)) {
    ctx.Log("slice " + job.name + ": reused " + base + ".npy");
    return s;
  }
  if (!damaged.empty()) ctx.Log("slice " + job.name + ": cache unreadable (" + damaged + ")");
  const auto t0 = std::chrono::steady_clock::now();
  SliceSpec spec;
  spec.lo = job.lo;
  spec.hi = job.hi;
  spec.points = job.points;
  const auto starts = SliceStarts(spec);
  QValueOptions opt;
  opt.horizon = ctx.profile.horizon;
  opt.samples = job.samples;
  opt.num_threads = ctx.options.threads;
  s.q = ComputeQValues(*job.policy, starts, opt);
  for (const auto& st : starts) s.x.push_back(st.theta);
  SaveCachedSlice(base, stamp, s);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ctx.Log("slice " + job.name + ": computed in " + experiment::Printf("%.1f s", secs));
  return s;
}

// ---- stage 3: slices ----

// What the figures and results stages read: the runs' series and the six Q-slices.
struct StudyData {
  std::vector<IterationSeries> series;      // seed 0 of each algorithm
  std::vector<std::vector<double>> shares;  // per algorithm, per seed: share successful
  std::unique_ptr<RunDirectory> real_run;   // real-dyn seed 0
  IterationSeries real_series;              // of real_run
  std::vector<RetrainRecord> retrains;      // of real_run
  CollapsePair pair;                        // Fig. 3's iterations i, j = i + 1
  CachedSlice a, b, c, d, left, anti;       // Fig. 3 (a)-(d), Fig. 4 (a), (b)
  bool runs_read = false, slices_read = false;
  const IterationSeries& real() const { return real_series; }
  QNetWeights Net(int i) const { return real_run->ReadIteration(i, false).fit.net; }
};

// What the slices read: the real-dyn run (seed 0) and its Fig. 3 iterations.
void ReadRealRun(const Pipeline& ctx, StudyData* data) {
  if (data->real_run) return;
  const std::string dir = ctx.SeedDir(Algorithm::kBsfRealDyn, 0);
  if (!RunDirectory::Exists(dir))
    throw StoreError(dir + ": no run (run without --figures-only first)");
  data->real_run = std::make_unique<RunDirectory>(dir);
  data->real_series = ReadIterationSeries(*data->real_run);
  data->pair = PickCollapsePair(data->real());
  if (data->pair.success < 0)
    throw std::runtime_error("the real-dyn run needs at least two iterations for Fig. 3");
  ctx.Log("Fig. 3 iterations: " + data->pair.why);
}

// What the figures and results read beyond the slices: every algorithm's runs, the retrains.
void ReadRuns(const Pipeline& ctx, StudyData* data) {
  if (data->runs_read) return;
  ReadRealRun(ctx, data);
  data->shares.assign(3, {});
  for (int a = 0; a < 3; ++a) {
    for (int seed = 0; seed < ctx.profile.seeds; ++seed) {
      const std::string dir = ctx.SeedDir(kAlgorithms[a], seed);
      if (!RunDirectory::Exists(dir)) continue;
      const IterationSeries s = ReadIterationSeries(RunDirectory(dir));
      data->shares[a].push_back(SuccessShare(s));
      if (seed == 0) data->series.push_back(s);
    }
    if (static_cast<int>(data->series.size()) != a + 1) {
      throw StoreError(ctx.SeedDir(kAlgorithms[a], 0) +
                       ": no run (run without --figures-only first)");
    }
  }
  data->retrains = data->real_run->ListRetrains();
  data->runs_read = true;
}

// Fig. 3 (d)'s window: (b) around its largest jump in the inner half of the angle range (near
// +-T the jumps are the trivial ones into immediate failure), 50 of (b)'s steps wide.
void MagnifiedWindow(const CachedSlice& b, double* lo, double* hi) {
  const double T = kThetaThreshold;
  double centre = 0;
  for (const SliceJump& jump : FindLargestJumps(b.x, {b.q.q_left, b.q.q_right}, 64)) {
    const double mid = 0.5 * (jump.x0 + jump.x1);
    if (std::abs(mid) <= T / 2) {
      centre = mid;
      break;
    }
  }
  const double step = b.x.size() > 1 ? b.x[1] - b.x[0] : 1e-3;
  *lo = std::max(-T, centre - 25 * step);
  *hi = std::min(T, centre + 25 * step);
}

// The six slices; pi_i is greedy w.r.t. Q_i (the net fitted on pi_i's targets is Q_{i+1}).
void SliceStage(const Pipeline& ctx, StudyData* data) {
  if (data->slices_read) return;
  ReadRealRun(ctx, data);
  const Profile& p = ctx.profile;
  const double T = kThetaThreshold;
  const int i = data->pair.success, j = data->pair.collapse;
  const std::string si = std::to_string(i), sj = std::to_string(j);
  const std::string run_id = "bsf-real/" + SeedDirName(0) + "/";
  using experiment::BasePolicy;
  const auto pi_i = experiment::MakePolicy({BasePolicy::kGreedyNet, data->Net(i), 0});
  const auto pi_j = experiment::MakePolicy({BasePolicy::kGreedyNet, data->Net(j), 0});
  const auto eps_i = experiment::MakePolicy({BasePolicy::kGreedyNet, data->Net(i), kFig3Epsilon});
  const auto left = experiment::MakePolicy({BasePolicy::kLeft, {}, 0});
  const auto anti = experiment::MakePolicy({BasePolicy::kAntiAngle, {}, 0});
  const std::string greedy_i = "greedy:" + run_id + si, greedy_j = "greedy:" + run_id + sj;
  data->a = ThetaSlice(ctx, {"fig3a_pi" + si, pi_i.get(), greedy_i, -T, T, p.slice_points});
  data->b = ThetaSlice(ctx, {"fig3b_pi" + sj, pi_j.get(), greedy_j, -T, T, p.slice_points});
  data->c = ThetaSlice(ctx, {"fig3c_eps_pi" + si, eps_i.get(), "epsilon0.05:" + run_id + si, -T, T,
                             p.epsilon_points, p.epsilon_samples});
  double d_lo, d_hi;
  MagnifiedWindow(data->b, &d_lo, &d_hi);
  data->d = ThetaSlice(
      ctx, {"fig3d_pi" + sj + "_magnified", pi_j.get(), greedy_j, d_lo, d_hi, p.magnify_points});
  data->left = ThetaSlice(ctx, {"fig4a_left", left.get(), "left", -T, T, p.slice_points});
  data->anti =
      ThetaSlice(ctx, {"fig4b_antiangle", anti.get(), "anti-angle", -T, T, p.slice_points});
  data->slices_read = true;
}

// ---- stage 4: figures ----

// A slice as Fig. 3/4 panel data; `fitted` >= 0 adds Q_fitted's lines along it.
QSliceData SliceData(const StudyData& data, const CachedSlice& s, const std::string& policy,
                     int fitted) {
  QSliceData d;
  d.policy = policy;
  d.x = s.x;
  d.truth = s.q;
  if (fitted >= 0 && fitted < static_cast<int>(data.real().iteration.size())) {
    d.fitted_name = "Q_" + std::to_string(fitted);
    std::vector<CartPoleState> starts(s.x.size());
    for (size_t k = 0; k < s.x.size(); ++k) starts[k].theta = s.x[k];
    EvaluateNetAlong(data.Net(fitted), starts, &d.fitted_left, &d.fitted_right);
  }
  return d;
}

Figure Fig1(const Profile& p, const StudyData& data) {
  Figure f;
  f.stem = "fig1";
  f.columns = 3;
  const char* stems[] = {"fig1a_nfq", "fig1b_bsf", "fig1c_bsf_real"};
  for (int a = 0; a < 3; ++a) {
    // one scale for all three panels: returns from 0 to the step cap
    plot::PlotState state;
    state.auto_fit = false;
    state.limits.x = {-1, static_cast<double>(p.iterations)};
    state.limits.y = {-0.03 * p.eval_max_steps, 1.05 * p.eval_max_steps};
    state.y2_limits = {-0.03, 1.05};  // the share axis: 0 and 1 level with 0 and the cap
    plot::PlotSpec spec = PolicyPerformancePlot(data.series[a], kAlgorithmTitles[a]);
    spec.legend = a == 0;  // one legend for the row, in the panel with the most room
    f.panels.push_back({stems[a], spec, state});
  }
  f.panel_height_in = 2.1;
  f.font_pt = 7;  // three panels across the text width
  return f;
}

Figure Fig2(const Profile& p, const StudyData& data) {
  Figure f;
  f.stem = "fig2";
  f.columns = 1;
  f.panel_height_in = 2.6;
  f.panels.push_back({"fig2_retrain",
                      RetrainPlot(data.real(), data.retrains, p.retrain_first, p.retrain_last,
                                  "BSF-NFQ-real-dyn: original vs retrained on saved targets (" +
                                      std::to_string(p.retrain_seeds) + " seeds)"),
                      {}});
  return f;
}

Figure Fig3(const StudyData& data) {
  const int i = data.pair.success, j = data.pair.collapse;
  const std::string si = std::to_string(i), sj = std::to_string(j);
  Figure f;
  f.stem = "fig3";
  f.columns = 2;
  f.panels.push_back(
      {"fig3a",
       QSlicePlot(SliceData(data, data.a, "pi_" + si, i + 1), "(a) policy from iteration " + si),
       {}});
  f.panels.push_back(
      {"fig3b",
       QSlicePlot(SliceData(data, data.b, "pi_" + sj, j + 1), "(b) policy from iteration " + sj),
       {}});
  f.panels.push_back({"fig3c",
                      QSlicePlot(SliceData(data, data.c, "eps_pi_" + si, i + 1),
                                 "(c) epsilon-greedy (0.05), iteration " + si),
                      {}});
  f.panels.push_back({"fig3d",
                      QSlicePlot(SliceData(data, data.d, "pi_" + sj, j + 1),
                                 "(d) iteration " + sj + ", magnified"),
                      {}});
  return f;
}

Figure Fig4(const StudyData& data) {
  Figure f;
  f.stem = "fig4";
  f.columns = 2;
  f.panels.push_back(
      {"fig4a",
       QSlicePlot(SliceData(data, data.left, "left", -1), "(a) policy that always pushes left"),
       {}});
  f.panels.push_back(
      {"fig4b",
       QSlicePlot(SliceData(data, data.anti, "anti", -1), "(b) policy against the pole angle"),
       {}});
  return f;
}

std::vector<std::string> FigureStage(const Pipeline& ctx, const StudyData& data) {
  std::vector<std::string> written;
  std::vector<Figure> figures = {Fig1(ctx.profile, data), Fig2(ctx.profile, data), Fig3(data),
                                 Fig4(data)};
  if (ctx.profile.claims) {
    for (Figure& f : BuildClaimsReport(ctx.profile, ctx.options.out_dir).figures)
      figures.push_back(std::move(f));
  }
  for (Figure f : figures) {
    // physical size: the text width (or --fig-width) at --dpi; heights keep their proportion
    if (ctx.options.figure_width_in > 0) {
      f.panel_height_in *= ctx.options.figure_width_in / f.width_in;
      f.width_in = ctx.options.figure_width_in;
    }
    if (ctx.options.figure_dpi > 0) f.dpi = ctx.options.figure_dpi;
    for (auto& file : WriteFigure(f, ctx.options.out_dir + "/figures")) written.push_back(file);
  }
  return written;
}

// ---- stage 5: results ----

std::string Fixed(double v, int digits) { return experiment::Printf("%.*f", digits, v); }

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / v.size();
}

double Std(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  const double m = Mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}

void WriteShares(const Profile& p, const StudyData& data, std::ostringstream& md) {
  md << "# qscope reproduction: profile `" << p.name << "`\n\n";
  md << "qscope " << kVersion << "; " << p.iterations << " iterations x " << p.seeds
     << " seed(s) per algorithm, data set " << p.dataset_size << " transitions, K = " << p.horizon
     << ", evaluation " << p.eval_episodes << " episodes x " << p.eval_max_steps << " steps.\n\n";
  md << "## Share of iterations with a successful policy\n\n";
  md << "| algorithm | per seed | mean | std over seeds | paper |\n|---|---|---|---|---|\n";
  const char* paper_share[] = {"not given (least robust)", "not given (between)", "28%"};
  for (int a = 0; a < 3; ++a) {
    const std::vector<double>& shares = data.shares[a];
    std::string per_seed;
    for (double s : shares) per_seed += (per_seed.empty() ? "" : ", ") + Fixed(100 * s, 0) + "%";
    md << "| " << kAlgorithmTitles[a] << " | " << per_seed << " | " << Fixed(100 * Mean(shares), 1)
       << "% | " << Fixed(100 * Std(shares), 1) << "% | " << paper_share[a] << " |\n";
  }
}

void WriteRetrainTable(const StudyData& data, std::ostringstream& md) {
  md << "\n## Retraining on saved targets (Fig. 2, real-dyn seed 0)\n\n";
  md << "| iteration | original | retrains | median | q1 | q3 | min | max | successful |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : SummarizeRetrains(data.real(), data.retrains)) {
    md << "| " << r.iteration << " | " << Fixed(r.original, 1) << " | " << r.count << " | "
       << Fixed(r.median, 1) << " | " << Fixed(r.q1, 1) << " | " << Fixed(r.q3, 1) << " | "
       << Fixed(r.min, 1) << " | " << Fixed(r.max, 1) << " | " << Fixed(100 * r.share_successful, 0)
       << "% |\n";
  }
}

void WriteJumpTable(const StudyData& data, std::ostringstream& md) {
  md << "\n## Q-slices: discontinuities (jumps between neighbouring points > " << kJumpThreshold
     << ")\n\n";
  md << "Fig. 3 uses iterations " << data.pair.success << " and " << data.pair.collapse
     << " of the real-dyn run: " << data.pair.why << ".\n\n";
  md << "| slice | points | jumps > " << kJumpThreshold
     << " | largest jump | at theta |\n|---|---|---|---|---|\n";
  struct Row {
    const char* name;
    const CachedSlice* s;
  };
  for (const Row& r :
       {Row{"Fig. 3a greedy pi_i", &data.a}, Row{"Fig. 3b greedy pi_i+1", &data.b},
        Row{"Fig. 3c epsilon-greedy pi_i", &data.c}, Row{"Fig. 3d magnified", &data.d},
        Row{"Fig. 4a always-left", &data.left}, Row{"Fig. 4b anti-angle", &data.anti}}) {
    const JumpSummary js = SummarizeJumps(r.s->x, r.s->q, kJumpThreshold);
    md << "| " << r.name << " | " << r.s->x.size() << " | " << js.count_above << " | "
       << Fixed(js.largest, 3) << " | " << Fixed(js.largest_at, 6) << " |\n";
  }
}

// Writes DIR/results.md and returns its path; `minutes` is this invocation's wall-clock.
std::string ResultsStage(const Pipeline& ctx, const StudyData& data, double minutes) {
  std::ostringstream md;
  WriteShares(ctx.profile, data, md);
  WriteRetrainTable(data, md);
  WriteJumpTable(data, md);
  if (ctx.profile.claims) md << BuildClaimsReport(ctx.profile, ctx.options.out_dir).markdown;
  md << "\nThis invocation took " << Fixed(minutes, 1) << " minutes"
     << (ctx.options.figures_only ? " (figures only)" : "") << ".\n";
  const std::string path = ctx.options.out_dir + "/results.md";
  WriteFileAtomic(path, md.str());
  return path;
}

}  // namespace

// ---- Reproduce ----

std::vector<std::string> Reproduce(const ReproduceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Pipeline ctx{options};
  const std::vector<Stage> stages = ProfileStages(options.profile);
  const auto selected = [&](const std::string& name) {
    return options.only.empty() ||
           std::find(options.only.begin(), options.only.end(), name) != options.only.end();
  };
  for (const std::string& name : options.only) {
    if (std::none_of(stages.begin(), stages.end(),
                     [&](const Stage& s) { return s.name == name; })) {
      std::string names;
      for (const Stage& s : stages) names += (names.empty() ? "" : ", ") + s.name;
      throw std::invalid_argument("no stage '" + name + "' in profile " + options.profile.name +
                                  " (stages: " + names + ")");
    }
  }
  MakeDirectories(options.out_dir + "/data");
  MakeDirectories(options.out_dir + "/figures");
  StudyData data;
  std::vector<std::string> written;
  bool trained = false;
  for (const Stage& stage : stages) {
    if (!selected(stage.name)) continue;
    const auto stage_start = std::chrono::steady_clock::now();
    const double stage_cpu = ProcessCpuSeconds();
    std::string timed = stage.name;  // the train stages run as one: timed under the first
    switch (stage.kind) {
      case StageKind::kTrain:  // the selected train stages together, at the first of them
        if (!options.figures_only && !trained) {
          std::vector<Stage> train_stages;
          for (const Stage& t : stages) {
            if (t.kind != StageKind::kTrain || !selected(t.name)) continue;
            train_stages.push_back(t);
            if (t.name != stage.name) timed += "+" + t.name;
          }
          TrainStages(ctx, train_stages);
          trained = true;
        } else {
          continue;  // trained with the first train stage (or --figures-only)
        }
        break;
      case StageKind::kRetrain:
        if (!options.figures_only) RetrainStage(ctx);
        break;
      case StageKind::kSlices:
        SliceStage(ctx, &data);
        break;
      case StageKind::kModelError:
        if (!options.figures_only) {
          ctx.Log("model error of every BSF-NFQ run");
          ModelErrorStage(options.profile, options.out_dir, {options.threads, options.log},
                          options.shard);
        }
        break;
      case StageKind::kSensitivity:
        if (!options.figures_only) {
          ctx.Log("sensitivity: retraining real-dyn seed 0 under every stopping setting");
          SensitivityStage(options.profile, options.out_dir, {options.threads, options.log},
                           options.shard);
        }
        break;
      case StageKind::kFigures:
        ReadRuns(ctx, &data);
        SliceStage(ctx, &data);
        for (auto& file : FigureStage(ctx, data)) written.push_back(file);
        break;
      case StageKind::kResults: {
        ReadRuns(ctx, &data);
        SliceStage(ctx, &data);
        const double minutes =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 60;
        written.push_back(ResultsStage(ctx, data, minutes));
        break;
      }
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_start).count();
    ctx.Log(experiment::Printf("stage %s: %.1f s wall, %.1f s CPU", timed.c_str(), wall,
                               ProcessCpuSeconds() - stage_cpu));
  }
  return written;
}

}  // namespace qscope::figures
