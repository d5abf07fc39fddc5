// `qscope reproduce`: every computation the paper's figures need, resumable, then the figures
// and results.md, in five named stages: train (experiment/train.h, a study per algorithm),
// retrain (experiment/retrain.h), slices (cached as .npy with a JSON stamp of their
// parameters), figures, results. All in-process; each stage resumes what it finds on disk.
//
// Output layout (DIR):
//   runs/<algo>/seed_SSSS/    run directories (docs/run_directory.md)
//   data/<slice>.npy/.json    computed Q-slices and their parameters
//   figures/                  fig1.png ... fig4.png, one SVG + CSV per panel
//   results.md                the numbers table
#pragma once

#include <string>
#include <vector>

#include "experiment/job.h"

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
};

// Looks up a profile by name; false when unknown.
bool FindProfile(const std::string& name, Profile* out);
std::vector<std::string> ProfileNames();

struct ReproduceOptions {
  Profile profile;
  std::string out_dir;
  int threads = 0;              // 0 = all cores; results do not depend on it
  bool figures_only = false;    // skip training/retraining; use what DIR holds
  experiment::ProgressLog log;  // progress lines of every stage; empty = quiet
};

// Runs the whole pipeline. Throws on failure (RequestError, StoreError or std::runtime_error
// naming the stage's problem). Returns the files written by the figure and results stages.
std::vector<std::string> Reproduce(const ReproduceOptions& options);

}  // namespace qscope::figures
