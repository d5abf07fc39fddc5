// Pieces shared by train, retrain and merge: index lists, shards, one fit + evaluation.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/evaluate.h"
#include "core/train.h"
#include "store/run_dir.h"

namespace qscope::cli {

// Parses "3", "0-2", "1,4,7-9" into a sorted list of distinct non-negative integers.
// Throws UsageError naming `flag`.
std::vector<int> ParseIndexList(const std::string& flag, const std::string& text);

// Parses "K/N" with 1 <= K <= N; empty text means 1/1. Throws UsageError naming `flag`.
void ParseShard(const std::string& flag, const std::string& text, int* k, int* n);

// The K-th (1-based) of N disjoint parts of `count` tasks: task t belongs to part t % N + 1.
std::vector<int> ShardTasks(int count, int k, int n);

// Fits a Q-net on `targets` and evaluates its greedy policy with the run's settings.
struct FitAndEvalResult {
  FitRecord fit;
  EvaluationSummary eval;
  double seconds_fit = 0, seconds_eval = 0;
};
FitAndEvalResult FitAndEvaluate(const RunConfig& config, const Eigen::MatrixXf& inputs,
                                const std::vector<double>& targets, uint64_t fit_seed,
                                const QNetWeights* init, int num_threads);

// "1h02m", "3m05s", "12s".
std::string FormatDuration(double seconds);

}  // namespace qscope::cli
