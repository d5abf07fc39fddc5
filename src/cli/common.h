// Shared command-line pieces: policy selection, state parsing, validated numbers, output,
// progress.
//
// Section index: policies | states and ranges | rollout control | numbers as text | progress
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "core/cartpole.h"
#include "core/policy.h"
#include "core/rollout.h"

namespace qscope::cli {

// ---- policies ----

// --policy NAME [--epsilon E]: the simple policies of the paper, optionally epsilon-greedy;
// or --run DIR --iteration I [--retrain-seed J]: greedy w.r.t. a trained net of a run
// directory (iteration I's net, or its J-th retrained net), optionally epsilon-greedy.
struct PolicyArgs {
  std::string name = "left";  // left | anti-angle
  double epsilon = 0;         // > 0 wraps the policy in epsilon-greedy
  std::string run;            // run directory; non-empty selects the greedy-net policy
  int iteration = -1;         // required with run
  int retrain_seed = -1;      // >= 0: the retrained net retrain/IIII/seed_JJJJ
  bool name_given = false;    // set by the parser when --policy was on the command line
};

void AddPolicyOptions(CLI::App& cmd, PolicyArgs& args);
// Builds the policy; throws UsageError naming the flag for unknown names or bad epsilon.
std::shared_ptr<const Policy> BuildPolicy(const PolicyArgs& args);

// ---- states and ranges ----

// Parses "x=0,x_dot=0.1,theta_dot=0" (any subset of the four names, each at most once).
// Unnamed variables are 0. Throws UsageError naming `flag`.
CartPoleState ParseStateAssignments(const std::string& flag, const std::string& text,
                                    bool* assigned = nullptr);

// Parses "LO:HI" with LO < HI, both finite. Throws UsageError naming `flag`.
void ParseRange(const std::string& flag, const std::string& text, double* lo, double* hi);

// Fails with a UsageError naming `flag` when the file cannot be created.
void RequireWritableFile(const std::string& flag, const std::string& path);

// ---- rollout control ----

// --threads N --trig exact|simd: how a rollout job runs (RolloutControl, core/rollout.h).
struct RolloutControlArgs {
  int threads = 0;  // 0 = all cores
  std::string trig = "exact";
};
void AddRolloutControlOptions(CLI::App& cmd, RolloutControlArgs& args);
// Threads >= 0, trig exact or simd (simd needs a build with SLEEF); throws UsageError naming the
// flag otherwise.
RolloutControl ParseRolloutControl(const RolloutControlArgs& args);

// ---- numbers as text ----

// Shortest text that reads back to the same double.
std::string FormatDouble(double v);
// Writes the same text at `out` (room for 32 chars) and returns the end; for bulk CSV output.
char* AppendDouble(char* out, double v);

// ---- progress ----

// Prints one progress line of a library job (experiment/job.h) to stderr.
void PrintProgressLine(const std::string& line);

// Runs `work` while a background thread prints "label: done/total (pct) eta" to stderr about
// twice a second (only when stderr is a terminal or QSCOPE_PROGRESS=1), then a final line.
void RunWithProgress(const std::string& label, int64_t total, std::atomic<int64_t>& done,
                     const std::function<void()>& work);

}  // namespace qscope::cli
