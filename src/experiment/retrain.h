// Retraining as a library (the paper's Fig. 2 data): refit listed iterations of a run on their
// saved targets with fresh seeds and evaluate each policy, into DIR/retrain/. Finished
// (iteration, seed) tasks are skipped, so an interrupted job continues where it stopped.
#pragma once

#include <vector>

#include "experiment/job.h"
#include "experiment/shards.h"
#include "store/run_dir.h"

namespace qscope::experiment {

struct RetrainRequest {
  std::vector<int> iterations;  // each must be complete in the run
  int seeds = 100;              // fresh seed indices 0 .. seeds - 1 per iteration
  Shard shard;  // only this part's tasks; task t = (iterations[t / seeds], t % seeds)
};

struct RetrainResult {
  int ran = 0;      // tasks computed by this call
  int in_part = 0;  // tasks of the shard, done before or now
};

// Runs the shard's unfinished tasks in order: iteration i, seed index j refits i's targets with
// RetrainFitSeed(run seed, i, j) and evaluates the greedy policy (as the run's iterations), then
// rewrites retrain.csv. Throws RequestError when an iteration is not complete or retrain/
// cannot be written, std::invalid_argument for seeds < 1.
RetrainResult Retrain(const RunDirectory& run, const RetrainRequest& request,
                      const JobControl& control);

}  // namespace qscope::experiment
