// Training as a library: one run directory (create or resume, iterate, write every record) and
// a study of one run per seed, optionally one shard of it. `qscope train` and `qscope
// reproduce` both call these; docs/run_directory.md describes what they write.
#pragma once

#include <string>
#include <vector>

#include "experiment/job.h"
#include "experiment/shards.h"
#include "store/run_dir.h"

namespace qscope::experiment {

// How a training job runs (threads and the progress log from JobControl); nothing here is
// part of a run's numbers.
struct TrainOptions : JobControl {
  bool resume = false;  // continue a run found in the directory; without it a run there is an error
  int stop_after = 0;   // run at most this many new iterations (0 = to the end)
  std::string label;    // prefix of the progress lines; empty = the algorithm's name
};

// Where a run stands after a training call.
struct TrainResult {
  std::string dir;
  int complete = 0;    // leading complete iterations
  int iterations = 0;  // the run's planned iterations (run.json)
  int successful = 0;  // complete iterations whose greedy policy is successful
};

// Trains the run in `dir`: a new run is created with `wanted`'s settings and a fresh data set;
// an existing one (options.resume) continues after its last complete iteration, with `wanted`
// (when given) required to equal its run.json, or with run.json's settings when `wanted` is
// null. BSF-NFQ fits (or reads) the transition model first. Because each iteration depends only
// on the saved previous net and the seeds, a resumed run ends bit-identical to an uninterrupted
// one. Throws RequestError when the request does not fit the directory, StoreError for damaged
// files.
TrainResult TrainRun(const std::string& dir, const RunConfig* wanted, const TrainOptions& options);

// A study: one run per seed in dir/seed_SSSS (SeedDirName) with `config` and that seed.
struct StudyRequest {
  std::string dir;
  RunConfig config;        // every setting but the seed
  std::vector<int> seeds;  // task t trains seeds[t]
  Shard shard;             // only this part's tasks (ShardTasks)
  // each run collects its own data set, seeded with its run seed + 1 (so none is seed 0's, the
  // data set of a default study)
  bool dataset_per_seed = false;
};

// Trains the shard's runs (each as TrainRun, labelled "<algo> seed S") in lockstep: per round
// every run's next iteration, all their fits in one FitMlps call (threads over nets); then
// rewrites dir/study.csv from every run found there. Returns the shard's runs in seed order.
// Each run ends bit-identical to training it alone.
std::vector<TrainResult> TrainStudy(const StudyRequest& request, const TrainOptions& options);

// Several studies (e.g. one per algorithm) in one lockstep group: results per request.
std::vector<std::vector<TrainResult>> TrainStudies(const std::vector<StudyRequest>& requests,
                                                   const TrainOptions& options);

}  // namespace qscope::experiment
