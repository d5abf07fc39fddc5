// Section index: studies | the stages | reading | robustness | correlation | sensitivity |
// real-dyn share | BuildClaimsReport
#include "figures/claims_report.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/rng.h"
#include "experiment/stats.h"
#include "plot/colormap.h"
#include "store/atomic_file.h"

namespace qscope::figures {

using experiment::Interval;
using experiment::Printf;

// ---- studies ----

std::vector<ClaimsStudy> ClaimsStudies() {
  return {{Algorithm::kNfq, ModelVariant::kDelta64, "NFQ"},
          {Algorithm::kBsf, ModelVariant::kPaper, "BSF-NFQ, paper model (4 x 5-16-1, learned R)"},
          {Algorithm::kBsf, ModelVariant::kDelta64Reward, "BSF-NFQ, delta64 + learned R"},
          {Algorithm::kBsf, ModelVariant::kDelta64, "BSF-NFQ, delta64 (analytic R)"},
          {Algorithm::kBsfRealDyn, ModelVariant::kDelta64, "BSF-NFQ-real-dyn"}};
}

std::vector<ClaimsStudy> RealDynChecks() {
  return {
      {Algorithm::kBsfRealDyn, ModelVariant::kDelta64,
       "real-dyn, warm start (each fit from the previous net)", StudyVariant::kWarmStart},
      {Algorithm::kBsfRealDyn, ModelVariant::kDelta64,
       "real-dyn, own data set per seed (data seed = run seed + 1)", StudyVariant::kOwnDataset}};
}

namespace {

// Seeds of every bootstrap: one stream per statistic, fixed so reruns give the same bits.
uint64_t BootSeed(uint64_t a, uint64_t b = 0, uint64_t c = 0) {
  return DeriveSeed(0x5eed2025, {a, b, c});
}

std::string ModelErrorFile(const std::string& out_dir, const ClaimsStudy& s, int seed) {
  return out_dir + "/claims/model_error/" + StudyName(s.algorithm, s.model) + "/" +
         SeedDirName(seed) + ".json";
}

std::string Pct(double v) { return Printf("%.1f%%", 100 * v); }
std::string PctInterval(const Interval& i) {
  return Printf("%.1f%% [%.1f, %.1f]", 100 * i.estimate, 100 * i.lo, 100 * i.hi);
}
std::string NumInterval(const Interval& i, const char* fmt = "%.3f") {
  return Printf(fmt, i.estimate) + " [" + Printf(fmt, i.lo) + ", " + Printf(fmt, i.hi) + "]";
}

}  // namespace

// ---- the stages ----

namespace {
std::vector<ClaimsStudy> BsfStudies() {
  std::vector<ClaimsStudy> out;
  for (const ClaimsStudy& s : ClaimsStudies())
    if (s.algorithm == Algorithm::kBsf) out.push_back(s);
  return out;
}
}  // namespace

int ModelErrorTasks(const Profile& p) { return static_cast<int>(BsfStudies().size()) * p.seeds; }

void ModelErrorStage(const Profile& p, const std::string& out_dir,
                     const experiment::JobControl& control, const experiment::Shard& shard) {
  const std::vector<ClaimsStudy> studies = BsfStudies();
  for (int task : experiment::ShardTasks(ModelErrorTasks(p), shard)) {
    const ClaimsStudy& s = studies[task / p.seeds];
    const int seed = task % p.seeds;
    const std::string dir = SeedRunDir(out_dir, s.algorithm, seed, s.model);
    if (!RunDirectory::Exists(dir)) throw StoreError(dir + ": no run (train it first)");
    const RunDirectory run(dir);
    const std::string file = ModelErrorFile(out_dir, s, seed);
    MakeDirectories(file.substr(0, file.rfind('/')));
    experiment::MeasureModelErrors(run, experiment::ModelErrorIterations(run, p.model_error_every),
                                   file, control);
  }
}

std::vector<int> SensitivityIterations(const Profile& p, const IterationSeries& real) {
  const int n = static_cast<int>(real.iteration.size());
  const CollapsePair pair = PickCollapsePair(real);
  std::vector<int> out;
  for (int i : {pair.success, pair.collapse}) {
    if (i >= 0 && static_cast<int>(out.size()) < p.sensitivity_iterations) out.push_back(i);
  }
  for (int k = 1; k <= 2 && static_cast<int>(out.size()) < p.sensitivity_iterations; ++k) {
    int i = std::max(1, k * n / 3);
    while (i < n && std::find(out.begin(), out.end(), i) != out.end()) ++i;
    if (i < n) out.push_back(i);
  }
  std::sort(out.begin(), out.end());
  return out;
}

experiment::SensitivityRequest ProfileSensitivityRequest(const Profile& p,
                                                         const std::string& out_dir) {
  const RunDirectory run(SeedRunDir(out_dir, Algorithm::kBsfRealDyn, 0));
  experiment::SensitivityRequest q;
  q.iterations = SensitivityIterations(p, ReadIterationSeries(run));
  for (int patience : p.sensitivity_patience)
    for (int cap : p.sensitivity_caps) q.settings.push_back({patience, cap});
  q.seeds = p.sensitivity_seeds;
  q.out_dir = out_dir + "/claims/sensitivity";
  return q;
}

void SensitivityStage(const Profile& p, const std::string& out_dir,
                      const experiment::JobControl& control, const experiment::Shard& shard) {
  experiment::SensitivityRequest q = ProfileSensitivityRequest(p, out_dir);
  q.shard = shard;
  const RunDirectory run(SeedRunDir(out_dir, Algorithm::kBsfRealDyn, 0));
  experiment::RunSensitivity(run, q, control);
}

namespace {

// ---- reading ----

// One run of the robustness table.
struct RunRow {
  int seed = 0;
  double share = 0;          // successful iterations / complete iterations
  double one_step_mse = -1;  // sum over the state variables of the validation MSE (-1: none)
  double reward_mse = -1;    // the reward net's (-1: none)
  double k_step = -1;        // mean |Q_model - Q_true| over measured iterations (-1: none)
  double q_scale = 0;        // mean Q_true there
};

std::vector<RunRow> ReadStudy(const Profile& p, const std::string& out_dir, const ClaimsStudy& s) {
  std::vector<RunRow> rows;
  const int seeds = ProfileSeeds(p, s.algorithm, s.variant);
  for (int seed = 0; seed < seeds; ++seed) {
    const std::string dir = SeedRunDir(out_dir, s.algorithm, seed, s.model, s.variant);
    if (!RunDirectory::Exists(dir)) throw StoreError(dir + ": no run (train it first)");
    const RunDirectory run(dir);
    RunRow r;
    r.seed = seed;
    r.share = SuccessShare(ReadIterationSeries(run));
    if (s.algorithm == Algorithm::kBsf) {
      const nlohmann::json m = nlohmann::json::parse(ReadFile(dir + "/model/model.json"));
      r.one_step_mse = 0;
      const auto& fits = m.at("fits");
      for (size_t k = 0; k < fits.size(); ++k) {
        const double v = fits[k].value("val_mse_original_units", -1.0);
        if (k < 4) r.one_step_mse += v;
        if (k == 4) r.reward_mse = v;
      }
      const std::string file = ModelErrorFile(out_dir, s, seed);
      if (!PathExists(file)) throw StoreError(file + ": missing (run the model-error stage)");
      double sum = 0, scale = 0;
      int n = 0;
      const nlohmann::json errors = nlohmann::json::parse(ReadFile(file));
      for (const auto& j : errors.at("records")) {
        sum += j.at("mean_abs_q").get<double>();
        scale += j.at("mean_true_q").get<double>();
        ++n;
      }
      if (n) r.k_step = sum / n, r.q_scale = scale / n;
    }
    rows.push_back(r);
  }
  return rows;
}

// ---- robustness ----

struct StudyRows {
  ClaimsStudy study;
  std::vector<RunRow> rows;
  Interval share;
};

// Each study's runs and its mean share with a bootstrap interval (seed BootSeed(7, (*k)++)).
std::vector<StudyRows> ReadStudies(const Profile& p, const std::string& out_dir,
                                   const std::vector<ClaimsStudy>& list, uint64_t* k) {
  std::vector<StudyRows> out;
  for (const ClaimsStudy& s : list) {
    StudyRows sr{s, ReadStudy(p, out_dir, s), {}};
    std::vector<double> shares;
    for (const RunRow& r : sr.rows) shares.push_back(r.share);
    sr.share = experiment::BootstrapMean(shares, p.bootstrap_resamples, BootSeed(7, (*k)++));
    out.push_back(sr);
  }
  return out;
}

void WriteRobustness(const Profile& p, const std::vector<StudyRows>& studies,
                     std::ostringstream& md) {
  md << "\n## Claim 1: BSF-NFQ is less robust than BSF-NFQ-real-dyn (model error matters)\n\n";
  md << "> Paper (sec. 4, Fig. 1): NFQ is the least robust, BSF-NFQ with a learned model lies "
        "between, BSF-NFQ-real-dyn is the most robust (28 % successful iterations).\n\n";
  md << "Share of successful iterations over " << p.iterations
     << " iterations per run; mean over seeds with a bootstrap 95 % interval ("
     << p.bootstrap_resamples
     << " resamples of the seeds). One-step error: the model's "
        "validation MSE in original units, summed over the four state variables; K-step error: "
        "mean |Q_model - Q_true| of the K = "
     << p.horizon
     << " rollouts from the data set's next "
        "states under the iteration's greedy policy, averaged over iterations 0, "
     << p.model_error_every << ", " << 2 * p.model_error_every << ", ...\n\n";
  md << "| algorithm / model | seeds | share per seed | mean [95 % CI] | one-step MSE (median) | "
        "K-step mean abs(Q error) (median) | mean Q_true |\n|---|---|---|---|---|---|---|\n";
  for (const StudyRows& s : studies) {
    std::string per_seed;
    std::vector<double> one, k, scale;
    for (const RunRow& r : s.rows) {
      per_seed += (per_seed.empty() ? "" : ", ") + Printf("%.0f%%", 100 * r.share);
      if (r.one_step_mse >= 0) one.push_back(r.one_step_mse);
      if (r.k_step >= 0) k.push_back(r.k_step), scale.push_back(r.q_scale);
    }
    md << "| " << s.study.title << " | " << s.rows.size() << " | " << per_seed << " | "
       << PctInterval(s.share) << " | "
       << (one.empty() ? "-" : Printf("%.2e", experiment::Quantile(one, 0.5))) << " | "
       << (k.empty() ? "- (exact)" : Printf("%.3g", experiment::Quantile(k, 0.5))) << " | "
       << (scale.empty() ? "-" : Printf("%.1f", experiment::Quantile(scale, 0.5))) << " |\n";
  }
  const double nfq = studies[0].share.estimate, paper = studies[1].share.estimate;
  const double d64 = studies[3].share.estimate, real = studies[4].share.estimate;
  const bool order = nfq < paper && paper < real;
  const bool separated = studies[1].share.hi < studies[4].share.lo;
  const size_t fewest = std::min(studies[1].rows.size(), studies[4].rows.size());
  md << "\nVerdict: the paper's order NFQ < BSF-NFQ < real-dyn "
     << (order ? "holds" : "does not hold") << " in the means for the paper-like model ("
     << Pct(nfq) << ", " << Pct(paper) << ", " << Pct(real) << ")";
  if (fewest < 3) {
    md << "; with " << fewest << " seed(s) that is **not comparable** (no spread to judge by).";
  } else if (!order) {
    md << ": **not reproduced**.";
  } else if (separated) {
    md << ", and the paper model's interval lies below real-dyn's: **reproduced**.";
  } else {
    md << ", but the intervals of BSF-NFQ (paper model) and real-dyn overlap: **order "
          "reproduced in the means, not significant**.";
  }
  // the K-step errors that explain the order, from the table's medians
  const auto median_k = [](const StudyRows& s) {
    std::vector<double> k, q;
    for (const RunRow& r : s.rows)
      if (r.k_step >= 0) k.push_back(r.k_step), q.push_back(r.q_scale);
    return k.empty() ? std::pair<double, double>{0, 0}
                     : std::pair<double, double>{experiment::Quantile(k, 0.5),
                                                 experiment::Quantile(q, 0.5)};
  };
  const auto [k64, q64] = median_k(studies[3]);
  const auto [kpaper, qpaper] = median_k(studies[1]);
  md << " With our default delta64 model BSF-NFQ gives " << Pct(d64) << " vs real-dyn " << Pct(real)
     << "; its K-step error is " << Printf("%.3g", k64) << " (" << Pct(q64 > 0 ? k64 / q64 : 0)
     << " of the mean Q_true), the paper model's " << Printf("%.3g", kpaper) << " ("
     << Pct(qpaper > 0 ? kpaper / qpaper : 0)
     << "). A tiny one-step error can still grow over K steps (plausibly where the greedy "
        "policy's switching surface sends nearby states apart; not checked here); the plot "
        "claims_robustness shows share against K-step error per run.\n";
}

Figure RobustnessFigure(const std::vector<StudyRows>& studies) {
  plot::PlotSpec spec;
  spec.title = "share of successful iterations vs the model's K-step error (one point per run)";
  spec.x.label = "mean |Q_model - Q_true| over the targets (log)";
  spec.x.scale = plot::AxisScale::kLog;
  spec.y.label = "share of successful iterations";
  int colour = 0;
  for (const StudyRows& s : studies) {
    if (s.study.algorithm == Algorithm::kBsf) {
      // short legend names: the long titles leave the axes too little width
      const std::string name = std::string("BSF-NFQ ") + ModelVariantName(s.study.model) +
                               (s.study.model == ModelVariant::kDelta64 ? " (analytic R)" : "");
      plot::Series pts =
          plot::MakeSeries(plot::SeriesKind::kScatter, name, plot::CycleColor(colour++));
      pts.marker_size = 4;
      for (const RunRow& r : s.rows) {
        if (r.k_step > 0) pts.x.push_back(r.k_step), pts.y.push_back(r.share);
      }
      spec.series.push_back(pts);
    } else {
      plot::Series line = plot::MakeSeries(plot::SeriesKind::kHLine, s.study.title + " (mean)",
                                           plot::CycleColor(colour++));
      line.value = s.share.estimate;
      line.dashed = true;
      spec.series.push_back(line);
    }
  }
  spec.legend_place = plot::LegendPlace::kOutsideRight;  // inside it covers runs
  Figure f;
  f.stem = "claims_robustness";
  f.panel_height_in = 2.8;
  f.columns = 1;
  f.panels.push_back({"claims_robustness", spec, {}});
  return f;
}

// ---- correlation ----

struct CorrelationRow {
  std::string x_name, y_name;
  Interval pooled;
  std::vector<Interval> per_iteration;
  int significant = 0;  // per-iteration intervals excluding 0
};

void WriteCorrelation(const Profile& p, const std::vector<RetrainRecord>& retrains,
                      const std::vector<int>& iterations, const std::vector<CorrelationRow>& rows,
                      std::ostringstream& md) {
  md << "\n## Claim 2: training and validation error do not correlate with policy performance\n\n";
  md << "> Paper (sec. 4): \"Training and validation error showed no correlation with the "
        "resulting policy performance.\"\n\n";
  md << "Spearman rank correlation (ties averaged) over the retrain stage's " << retrains.size()
     << " fits (real-dyn seed 0, iterations " << iterations.front() << "-" << iterations.back()
     << " x " << p.retrain_seeds
     << " seeds): within each iteration, and pooled with iteration "
        "fixed effects (ranks within each iteration, centred, then correlated). 95 % intervals: "
        "percentile bootstrap of the fits, resampled within iterations.\n\n";
  md << "| loss | performance | pooled rho [95 % CI] | per-iteration rho: median (min, max) | "
        "iterations whose CI excludes 0 |\n|---|---|---|---|---|\n";
  bool any = false;
  for (const CorrelationRow& r : rows) {
    std::vector<double> est;
    for (const Interval& i : r.per_iteration) est.push_back(i.estimate);
    const bool excl = r.pooled.lo > 0 || r.pooled.hi < 0;
    any = any || excl;
    const std::string spread = est.empty()
                                   ? "- (under 3 fits per iteration)"
                                   : Printf("%.2f (%.2f, %.2f)", experiment::Quantile(est, 0.5),
                                            *std::min_element(est.begin(), est.end()),
                                            *std::max_element(est.begin(), est.end()));
    md << "| " << r.x_name << " | " << r.y_name << " | " << NumInterval(r.pooled) << " | " << spread
       << " | " << r.significant << " of " << r.per_iteration.size() << " |\n";
  }
  md << "\nVerdict: "
     << (retrains.size() < 30 ? "**not comparable**: under 30 fits. "
         : any ? "**not reproduced as stated**: at least one pooled interval excludes 0 (see the "
                 "rows above for the size: a rank correlation of |rho| < 0.3 explains under 10 % "
                 "of the rank variance, so \"no useful correlation\" may still be fair)."
               : "**reproduced**: every pooled interval contains 0.")
     << " Scatter: claims_correlation (validation loss vs mean return, colour = iteration).\n";
}

Figure CorrelationFigure(const std::vector<RetrainRecord>& retrains,
                         const std::vector<int>& iterations) {
  plot::PlotSpec spec;
  spec.title = "retrained fits: best validation loss vs mean return (colour: iteration)";
  spec.x.label = "best validation MSE (log)";
  spec.x.scale = plot::AxisScale::kLog;
  spec.y.label = "mean return of the greedy policy";
  const double n = std::max<double>(1, iterations.size() - 1);
  for (size_t k = 0; k < iterations.size(); ++k) {
    const auto rgba = plot::ColormapColor(plot::Colormap::kViridis, k / n);
    plot::Series pts =
        plot::MakeSeries(plot::SeriesKind::kScatter, "iteration " + std::to_string(iterations[k]),
                         {rgba[0] / 255.f, rgba[1] / 255.f, rgba[2] / 255.f, 1});
    pts.marker_size = 2.5f;
    for (const RetrainRecord& r : retrains) {
      if (r.iteration == iterations[k] && r.fit.best_val > 0)
        pts.x.push_back(r.fit.best_val), pts.y.push_back(r.eval.mean_return);
    }
    spec.series.push_back(pts);
  }
  spec.legend_place = plot::LegendPlace::kOutsideRight;
  Figure f;
  f.stem = "claims_correlation";
  // tall enough for one legend row per iteration beside the axes
  f.panel_height_in = std::max(2.8, 0.17 * static_cast<double>(iterations.size()) + 0.7);
  f.columns = 1;
  f.panels.push_back({"claims_correlation", spec, {}});
  return f;
}

std::vector<CorrelationRow> Correlations(const Profile& p, const std::vector<RetrainRecord>& rs,
                                         const std::vector<int>& iterations) {
  const size_t n = rs.size();
  std::vector<double> val(n), train(n), ret(n), ok(n);
  std::vector<int> group(n);
  for (size_t k = 0; k < n; ++k) {
    val[k] = rs[k].fit.best_val;
    train[k] = rs[k].fit.train_curve.empty() ? 0 : rs[k].fit.train_curve.back();
    ret[k] = rs[k].eval.mean_return;
    ok[k] = rs[k].eval.successful ? 1 : 0;
    group[k] = rs[k].iteration;
  }
  struct Pair {
    const char* xn;
    const std::vector<double>* x;
    const char* yn;
    const std::vector<double>* y;
  };
  const Pair pairs[] = {{"best validation loss", &val, "mean return", &ret},
                        {"final training loss", &train, "mean return", &ret},
                        {"best validation loss", &val, "successful (0/1)", &ok},
                        {"final training loss", &train, "successful (0/1)", &ok}};
  std::vector<CorrelationRow> out;
  uint64_t pi = 0;
  for (const Pair& pr : pairs) {
    CorrelationRow row;
    row.x_name = pr.xn;
    row.y_name = pr.yn;
    const auto pick = [&](std::span<const int> idx, std::vector<double>* a, std::vector<double>* b,
                          std::vector<int>* g) {
      a->clear(), b->clear(), g->clear();
      for (int i : idx) a->push_back((*pr.x)[i]), b->push_back((*pr.y)[i]), g->push_back(group[i]);
    };
    row.pooled = experiment::BootstrapInterval(
        static_cast<int>(n),
        [&](std::span<const int> idx) {
          std::vector<double> a, b;
          std::vector<int> g;
          pick(idx, &a, &b, &g);
          return experiment::PooledSpearman(a, b, g);
        },
        p.bootstrap_resamples, BootSeed(1, pi), 0.95, group);
    for (int it : iterations) {
      std::vector<int> members;
      for (size_t k = 0; k < n; ++k)
        if (group[k] == it) members.push_back(static_cast<int>(k));
      if (members.size() < 3) continue;
      const Interval i = experiment::BootstrapInterval(
          static_cast<int>(members.size()),
          [&](std::span<const int> idx) {
            std::vector<double> a, b;
            for (int m : idx) a.push_back((*pr.x)[members[m]]), b.push_back((*pr.y)[members[m]]);
            return experiment::Spearman(a, b);
          },
          std::min(p.bootstrap_resamples, 2000), BootSeed(2, pi, it));
      row.per_iteration.push_back(i);
      if (i.lo > 0 || i.hi < 0) ++row.significant;
    }
    out.push_back(row);
    ++pi;
  }
  return out;
}

// ---- sensitivity ----

void WriteSensitivity(const Profile& p, const experiment::SensitivityRequest& q,
                      const std::vector<experiment::SensitivityRecord>& records,
                      std::ostringstream& md, Figure* figure) {
  md << "\n## Claim 3: total epochs and patience do not change the variability\n\n";
  md << "> Paper (sec. 4): \"Adjusting hyperparameters like total epochs to train or patience "
        "for early stopping also showed no significant impact on the performance variability.\""
        "\n\n";
  const int comparisons =
      static_cast<int>(q.iterations.size() * (q.settings.size() - 1)) * 2;  // IQR and share
  const double level = 1 - 0.05 / std::max(comparisons, 1);
  md << "Real-dyn seed 0, iterations ";
  for (size_t k = 0; k < q.iterations.size(); ++k) md << (k ? ", " : "") << q.iterations[k];
  md << " (the Fig. 3 pair first), each refitted on its saved targets with " << q.seeds
     << " seeds under every patience x epoch cap; spread = IQR of the seeds' mean returns, and "
        "the share of successful policies, each with a bootstrap 95 % interval over seeds. "
        "Test: for each setting against the default (patience 50, cap 2000), the difference "
        "of IQR and of share, with a two-sample bootstrap interval at the Bonferroni level "
     << Printf("%.4f", level) << " (" << comparisons
     << " comparisons); a setting changes the spread significantly when that interval "
        "excludes 0. Fit seeds are those of the retrain stage, so the default setting's fits "
        "are the retrain stage's.\n\n";
  md << "| iteration | patience | cap | seeds | median return | IQR [95 % CI] | share successful "
        "[95 % CI] | epochs (median) | hit cap | IQR diff vs default [CI] | share diff [CI] "
        "|\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  int significant = 0;
  plot::PlotSpec spec;
  spec.title = "mean return of the refitted policies per stopping setting";
  spec.x.label = "stopping setting: patience / epoch cap";
  spec.y.label = "mean return";
  for (size_t si = 0; si < q.settings.size(); ++si) {
    spec.x.tick_labels.push_back(
        {static_cast<double>(si),
         Printf("%d / %d", q.settings[si].patience, q.settings[si].max_epochs)});
  }
  spec.legend_place = plot::LegendPlace::kOutsideRight;
  for (size_t ii = 0; ii < q.iterations.size(); ++ii) {
    const int it = q.iterations[ii];
    std::vector<double> base_ret, base_ok;
    for (const auto& r : records) {
      if (r.iteration == it && r.setting.patience == 50 && r.setting.max_epochs == 2000)
        base_ret.push_back(r.mean_return), base_ok.push_back(r.successful);
    }
    plot::Series boxes =
        plot::MakeSeries(plot::SeriesKind::kBoxes, "iteration " + std::to_string(it),
                         plot::CycleColor(static_cast<int>(ii)));
    boxes.box_width = 0.8 / q.iterations.size();
    for (size_t si = 0; si < q.settings.size(); ++si) {
      const auto& s = q.settings[si];
      std::vector<double> ret, ok, epochs;
      int caps = 0;
      for (const auto& r : records) {
        if (r.iteration != it || r.setting.patience != s.patience ||
            r.setting.max_epochs != s.max_epochs)
          continue;
        ret.push_back(r.mean_return), ok.push_back(r.successful), epochs.push_back(r.epochs);
        caps += r.hit_cap;
      }
      if (ret.empty()) continue;
      boxes.x.push_back(si + (ii + 0.5) / q.iterations.size() - 0.5);
      boxes.groups.push_back(ret);
      const uint64_t sid = ii * 100 + si;
      const Interval iqr = experiment::BootstrapInterval(
          static_cast<int>(ret.size()),
          [&](std::span<const int> idx) {
            std::vector<double> v;
            for (int k : idx) v.push_back(ret[k]);
            return experiment::Iqr(v);
          },
          p.bootstrap_resamples, BootSeed(3, sid));
      const Interval share = experiment::BootstrapMean(ok, p.bootstrap_resamples, BootSeed(4, sid));
      std::string diff_iqr = "-", diff_share = "-";
      const bool is_base = s.patience == 50 && s.max_epochs == 2000;
      if (!is_base && !base_ret.empty()) {
        const auto mean = [](const std::vector<double>& v) { return experiment::Mean(v); };
        const Interval di = experiment::BootstrapDifference(
            ret, base_ret, experiment::Iqr, p.bootstrap_resamples, BootSeed(5, sid), level);
        const Interval ds = experiment::BootstrapDifference(
            ok, base_ok, mean, p.bootstrap_resamples, BootSeed(6, sid), level);
        const bool si_sig = di.lo > 0 || di.hi<0, ss_sig = ds.lo> 0 || ds.hi < 0;
        significant += si_sig + ss_sig;
        diff_iqr = NumInterval(di, "%.0f") + (si_sig ? " **" : "");
        diff_share = Printf("%+.0f%% [%+.0f, %+.0f]", 100 * ds.estimate, 100 * ds.lo, 100 * ds.hi) +
                     (ss_sig ? " **" : "");
      }
      md << "| " << it << " | " << s.patience << " | " << s.max_epochs << " | " << ret.size()
         << " | " << Printf("%.0f", experiment::Quantile(ret, 0.5)) << " | "
         << NumInterval(iqr, "%.0f") << " | " << PctInterval(share) << " | "
         << Printf("%.0f", experiment::Quantile(epochs, 0.5)) << " | " << caps << " | " << diff_iqr
         << " | " << diff_share << " |\n";
    }
    spec.series.push_back(boxes);
  }
  md << "\n(** = significant at the Bonferroni level.) Verdict: "
     << (q.seeds < 10 ? Printf("**not comparable**: %d seeds per setting are too few to "
                               "detect a change (%d of %d comparisons significant).",
                               q.seeds, significant, comparisons)
         : significant == 0
             ? "**reproduced**: no setting changes the IQR or the share of successful policies "
               "significantly."
             : Printf("**not reproduced**: %d of %d comparisons are significant.", significant,
                      comparisons))
     << " Box plots: claims_sensitivity.\n";
  figure->stem = "claims_sensitivity";
  figure->columns = 1;
  figure->panel_height_in = 2.8;
  figure->panels.push_back({"claims_sensitivity", spec, {}});
}

// ---- real-dyn share ----

// The difference of mean share, check - default, with a two-sample bootstrap interval.
Interval ShareDifference(const Profile& p, const StudyRows& real, const StudyRows& check,
                         uint64_t seed) {
  std::vector<double> defaults, checked;
  for (const RunRow& r : real.rows) defaults.push_back(r.share);
  for (const RunRow& r : check.rows) checked.push_back(r.share);
  const auto mean = [](const std::vector<double>& v) { return experiment::Mean(v); };
  return experiment::BootstrapDifference(checked, defaults, mean, p.bootstrap_resamples, seed);
}

void WriteRealShare(const Profile& p, const StudyRows& real, const std::vector<StudyRows>& checks,
                    std::ostringstream& md) {
  md << "\n## Claim 4: BSF-NFQ-real-dyn has 28 % successful iterations on average\n\n";
  md << "> Paper (sec. 4): BSF-NFQ-real-dyn \"is successful in only 28 % of the iterations on "
        "average\" (no spread given).\n\n";
  std::vector<double> shares;
  for (const RunRow& r : real.rows) shares.push_back(r.share);
  md << "Ours: " << PctInterval(real.share) << " (mean over " << shares.size() << " seeds x "
     << p.iterations << " iterations, bootstrap 95 % interval over seeds; per seed from "
     << Pct(*std::min_element(shares.begin(), shares.end())) << " to "
     << Pct(*std::max_element(shares.begin(), shares.end())) << ").\n\n";
  const bool inside = real.share.lo <= 0.28 && 0.28 <= real.share.hi;
  md << "Verdict: "
     << (p.iterations < 100 ? "**not comparable** at this profile's size (the paper's share is "
                              "over 100 iterations; early iterations are rarely successful). "
         : inside           ? "**reproduced**: 28 % lies inside our interval. "
                            : "**not reproduced**: 28 % lies outside our interval. ")
     << "What we checked that could separate our number from the paper's: evaluation starts ("
     << p.eval_episodes << " fixed Gymnasium-style starts, seed 0, up to " << p.eval_max_steps
     << " steps; the paper does not say how many or which), termination (CartPole's box on the "
        "arrived-in state, targets r alone for terminal transitions, as eq. (1)-(3)), K = "
     << p.horizon
     << " (the paper's is 1000) and gamma = 0.99, no warm start (a new "
        "Glorot-uniform net each iteration, Keras' default initialiser), one data set of "
     << p.dataset_size
     << " random-policy transitions shared by every seed. Warm start and the data set are "
        "two choices the paper leaves open that could move the share; each is measured below "
        "as a real-dyn study of its own (same sizes, "
     << p.seeds
     << " seeds), against the default study (difference of the means with a two-sample "
        "bootstrap 95 % interval; it changes the share when the interval excludes 0).\n\n";
  md << "| real-dyn study | seeds | share per seed | mean [95 % CI] | difference to the default "
        "[95 % CI] | changes the share |\n|---|---|---|---|---|---|\n";
  const auto per_seed = [](const StudyRows& s) {
    std::string out;
    for (const RunRow& r : s.rows)
      out += (out.empty() ? "" : ", ") + Printf("%.0f%%", 100 * r.share);
    return out;
  };
  md << "| default (a new net each iteration, one data set) | " << real.rows.size() << " | "
     << per_seed(real) << " | " << PctInterval(real.share) << " | - | - |\n";
  uint64_t k = 0;
  for (const StudyRows& c : checks) {
    const Interval d = ShareDifference(p, real, c, BootSeed(11, k++));
    md << "| " << c.study.title << " | " << c.rows.size() << " | " << per_seed(c) << " | "
       << PctInterval(c.share) << " | "
       << Printf("%+.1f pp [%+.1f, %+.1f]", 100 * d.estimate, 100 * d.lo, 100 * d.hi) << " | "
       << (d.lo > 0 || d.hi < 0 ? "yes" : "no") << " |\n";
  }
}

}  // namespace

// ---- BuildClaimsReport ----

ClaimsReport BuildClaimsReport(const Profile& p, const std::string& out_dir) {
  ClaimsReport report;
  std::ostringstream md;
  md << "\n# The paper's claims (profile `" << p.name << "`)\n";
  uint64_t k = 0;  // the share intervals' seeds, one per study in reading order
  const std::vector<StudyRows> studies = ReadStudies(p, out_dir, ClaimsStudies(), &k);
  WriteRobustness(p, studies, md);
  report.figures.push_back(RobustnessFigure(studies));

  const RunDirectory real(SeedRunDir(out_dir, Algorithm::kBsfRealDyn, 0));
  const std::vector<RetrainRecord> retrains = real.ListRetrains();
  std::vector<int> iterations;
  for (const RetrainRecord& r : retrains)
    if (iterations.empty() || iterations.back() != r.iteration) iterations.push_back(r.iteration);
  if (retrains.empty()) throw StoreError(real.path() + ": no retrains (run the retrain stage)");
  WriteCorrelation(p, retrains, iterations, Correlations(p, retrains, iterations), md);
  report.figures.push_back(CorrelationFigure(retrains, iterations));

  const experiment::SensitivityRequest q = ProfileSensitivityRequest(p, out_dir);
  const auto records = experiment::ReadSensitivity(q);
  const size_t want = q.iterations.size() * q.settings.size() * q.seeds;
  if (records.size() != want) {
    throw StoreError(q.out_dir + ": " + std::to_string(records.size()) + " of " +
                     std::to_string(want) + " records (run the sensitivity stage)");
  }
  Figure sens;
  WriteSensitivity(p, q, records, md, &sens);
  report.figures.push_back(sens);

  WriteRealShare(p, studies.back(), ReadStudies(p, out_dir, RealDynChecks(), &k), md);
  md << "\nCommand: `qscope reproduce --profile " << p.name
     << " --out DIR` (stages: train-*, "
        "retrain, model-error, sensitivity, figures, results; `--only STAGE` runs one, every "
        "stage resumes; `--plan slurm` writes the cluster jobs).\n";
  report.markdown = md.str();
  return report;
}

}  // namespace qscope::figures
