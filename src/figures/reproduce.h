// `qscope reproduce`: every computation the paper's figures need, resumable, then the figures
// and results.md, in named stages (ProfileStages, data that the cluster plan reads too): train
// (experiment/train.h, a study per algorithm), retrain (experiment/retrain.h), slices (cached as
// .npy with a JSON stamp of their parameters), figures, results. All in-process; each stage
// resumes what it finds on disk.
//
// Output layout (DIR):
//   runs/<algo>/seed_SSSS/    run directories (docs/run_directory.md)
//   data/<slice>.npy/.json    computed Q-slices and their parameters
//   figures/                  fig1.png ... fig4.png, one SVG + CSV per panel
//   results.md                the numbers table
#pragma once

#include <string>
#include <vector>

#include "core/nfq.h"
#include "experiment/job.h"
#include "experiment/shards.h"
#include "store/run_dir.h"

namespace qscope::figures {

// Sizes of one reproduction. "paper" is the paper's; "quick" the same pipeline smaller (the
// README's main job); "tiny" is for the test suite.
struct Profile {
  std::string name;
  int iterations = 100;  // per algorithm and seed
  int seeds = 3;         // training seeds per algorithm
  int dataset_size = 20000;
  int horizon = 1000;  // K of the BSF targets and of the true-Q slices
  int eval_episodes = 1000;
  int eval_max_steps = 5000;
  int max_epochs = 2000;
  int retrain_first = 1, retrain_last = 20;  // Fig. 2 iterations
  int retrain_seeds = 100;
  int slice_points = 10000;    // Fig. 3 (a, b), Fig. 4
  int epsilon_points = 10000;  // Fig. 3 (c)
  int epsilon_samples = 100;   // rollouts per point and action for Fig. 3 (c)
  int magnify_points = 10000;  // Fig. 3 (d), inside the magnified window
  int figure_width = 800;      // pixels per panel
  int figure_height = 500;
  // The paper's claims (README "The paper's claims"; claims_report.h). Off in "paper", which
  // stays the paper's own experiments.
  bool claims = false;
  int claims_real_seeds = 0;   // real-dyn seeds (the share with confidence); 0: `seeds`
  int model_error_every = 10;  // iterations between K-step model-error measurements
  std::vector<int> sensitivity_patience = {10, 50, 200};
  std::vector<int> sensitivity_caps = {200, 2000};
  int sensitivity_iterations = 4;  // real-dyn seed 0: the Fig. 3 pair and two others
  int sensitivity_seeds = 100;
  int bootstrap_resamples = 10000;
};

// Looks up a profile by name; false when unknown.
bool FindProfile(const std::string& name, Profile* out);
std::vector<std::string> ProfileNames();

// ---- stages ----

enum class StageKind {
  kTrain,        // one algorithm's study: a run per seed (DIR/runs/<algo>/seed_SSSS)
  kRetrain,      // Fig. 2: iterations of the real-dyn seed-0 run refitted (its retrain/)
  kSlices,       // Fig. 3, 4's true-Q slices (DIR/data, cached)
  kFigures,      // DIR/figures
  kResults,      // DIR/results.md
  kModelError,   // claims: K-step error of every BSF-NFQ run's model (DIR/claims/model_error)
  kSensitivity,  // claims: retraining under other stopping settings (DIR/claims/sensitivity)
};

// A study's variation of its algorithm's runs. The claims check two choices the paper leaves
// open with real-dyn studies of their own: warm starts, and a data set per seed.
enum class StudyVariant {
  kDefault,     // a new net each iteration; one data set (seed 0) for every seed
  kWarmStart,   // each fit starts from the previous iteration's net
  kOwnDataset,  // each run its own data set, seeded with its run seed + 1
};

// One stage of a profile, as data: `reproduce` runs the stages in this order, and a cluster plan
// (reproduce_plan.h) makes a job of each, or a job array and a merge of a stage with tasks > 1,
// chained by `needs`.
struct Stage {
  std::string name;  // "train-nfq", "retrain", "slices", ...: --only and the plan's job names
  StageKind kind;
  Algorithm algorithm = Algorithm::kBsfRealDyn;  // kTrain: whose study; kRetrain: whose run
  ModelVariant model = ModelVariant::kDelta64;   // kTrain of BSF-NFQ: its model variant
  int tasks = 1;  // independent tasks a shard can take (train: seeds; retrain: iterations x seeds)
  std::vector<std::string> needs;  // stages whose output it reads
  bool light = false;  // seconds of work: a plan runs it in its closing job, not a job of its own
  StudyVariant variant = StudyVariant::kDefault;  // kTrain: its study's variation
};

// The stages of `p`, in order; every stage's needs come before it.
std::vector<Stage> ProfileStages(const Profile& p);
// The run settings of an algorithm's runs in `p` (seed 0; a study sets each run's seed).
RunConfig ProfileRunConfig(const Profile& p, Algorithm algorithm,
                           ModelVariant model = ModelVariant::kDelta64,
                           StudyVariant variant = StudyVariant::kDefault);
// Training seeds of an algorithm's study in `p` (real-dyn: claims_real_seeds when larger).
// A variant's study (claim 4's checks) has `seeds`.
int ProfileSeeds(const Profile& p, Algorithm algorithm,
                 StudyVariant variant = StudyVariant::kDefault);
// The iterations of the real-dyn run that the retrain stage refits.
std::vector<int> ProfileRetrainIterations(const Profile& p);
// DIR/runs/<algo> and DIR/runs/<algo>/seed_SSSS.
// A BSF-NFQ study with another model than delta64 is DIR/runs/bsf-<model>; a variant's study
// DIR/runs/<algo>-warm-start or <algo>-own-dataset.
std::string StudyDir(const std::string& out_dir, Algorithm algorithm,
                     ModelVariant model = ModelVariant::kDelta64,
                     StudyVariant variant = StudyVariant::kDefault);
std::string SeedRunDir(const std::string& out_dir, Algorithm algorithm, int seed,
                       ModelVariant model = ModelVariant::kDelta64,
                       StudyVariant variant = StudyVariant::kDefault);
// "bsf", "bsf-paper", "bsf-real-warm-start", ...: the study's directory name under DIR/runs.
std::string StudyName(Algorithm algorithm, ModelVariant model = ModelVariant::kDelta64,
                      StudyVariant variant = StudyVariant::kDefault);

struct ReproduceOptions {
  Profile profile;
  std::string out_dir;
  int threads = 0;                // 0 = all cores; results do not depend on it
  bool figures_only = false;      // skip training/retraining; use what DIR holds
  std::vector<std::string> only;  // names of the stages to run (ProfileStages); empty = all
  experiment::Shard shard;     // the sensitivity or model-error stage's part (the others ignore it)
  double figure_width_in = 0;  // figures' width in inches; 0: the paper's text width
  int figure_dpi = 0;          // PNG resolution; 0: 300
  experiment::ProgressLog log;  // progress lines of every stage; empty = quiet
};

// Runs the pipeline's stages (all, or options.only; a stage run alone needs its `needs` on
// disk). Throws on failure (RequestError, StoreError or std::runtime_error naming the stage's
// problem; std::invalid_argument for an unknown stage name). Returns the files written by the
// figure and results stages.
std::vector<std::string> Reproduce(const ReproduceOptions& options);

}  // namespace qscope::figures
