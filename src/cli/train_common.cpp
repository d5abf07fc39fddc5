#include "cli/train_common.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "cli/command.h"
#include "core/mlp.h"
#include "core/policy.h"

namespace qscope::cli {
namespace {

bool ParseNonNegative(const std::string& s, long* out) {
  if (s.empty() || s.size() > 9) return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  *out = std::strtol(s.c_str(), nullptr, 10);
  return true;
}

}  // namespace

std::vector<int> ParseIndexList(const std::string& flag, const std::string& text) {
  std::vector<int> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const size_t dash = item.find('-');
    long a, b;
    if (dash == std::string::npos) {
      if (!ParseNonNegative(item, &a))
        throw UsageError(flag, text, "'" + item + "' is not a non-negative integer");
      b = a;
    } else if (!ParseNonNegative(item.substr(0, dash), &a) ||
               !ParseNonNegative(item.substr(dash + 1), &b)) {
      throw UsageError(flag, text, "'" + item + "' is not a range A-B of non-negative integers");
    }
    if (b < a) throw UsageError(flag, text, "range '" + item + "' is inverted");
    if (b - a > 1000000) throw UsageError(flag, text, "range '" + item + "' is too long");
    for (long v = a; v <= b; ++v) out.push_back(static_cast<int>(v));
  }
  if (out.empty()) throw UsageError(flag, text, "empty list");
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void ParseShard(const std::string& flag, const std::string& text, int* k, int* n) {
  *k = 1;
  *n = 1;
  if (text.empty()) return;
  const size_t slash = text.find('/');
  long a, b;
  if (slash == std::string::npos || !ParseNonNegative(text.substr(0, slash), &a) ||
      !ParseNonNegative(text.substr(slash + 1), &b)) {
    throw UsageError(flag, text, "expected K/N, e.g. 2/8");
  }
  if (b < 1 || a < 1 || a > b) throw UsageError(flag, text, "need 1 <= K <= N");
  *k = static_cast<int>(a);
  *n = static_cast<int>(b);
}

std::vector<int> ShardTasks(int count, int k, int n) {
  std::vector<int> out;
  for (int t = 0; t < count; ++t) {
    if (t % n + 1 == k) out.push_back(t);
  }
  return out;
}

FitAndEvalResult FitAndEvaluate(const RunConfig& config, const Eigen::MatrixXf& inputs,
                                const std::vector<double>& targets, uint64_t fit_seed,
                                const QNetWeights* init, int num_threads) {
  FitAndEvalResult out;
  Eigen::RowVectorXf y(targets.size());
  for (size_t k = 0; k < targets.size(); ++k) y[k] = static_cast<float>(targets[k]);
  FitOptions fo = config.fit;
  fo.seed = fit_seed;
  auto t0 = std::chrono::steady_clock::now();
  FitResult fit;
  if (init) {
    const Mlp start = Mlp::FromQNetWeights(*init);
    fit = FitMlp(inputs, y, fo, &start);
  } else {
    fit = FitMlp(inputs, y, fo);
  }
  auto t1 = std::chrono::steady_clock::now();
  out.fit = ToFitRecord(fit, fit_seed);
  GreedyNetPolicy policy(out.fit.net);
  EvaluationOptions eo;
  eo.num_episodes = config.eval_episodes;
  eo.max_steps = config.eval_max_steps;
  eo.seed = config.eval_seed;
  eo.num_threads = num_threads;
  out.eval = EvaluatePolicy(policy, eo);
  auto t2 = std::chrono::steady_clock::now();
  out.seconds_fit = std::chrono::duration<double>(t1 - t0).count();
  out.seconds_eval = std::chrono::duration<double>(t2 - t1).count();
  return out;
}

std::string FormatDuration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  } else if (s >= 60) {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lds", s);
  }
  return buf;
}

}  // namespace qscope::cli
