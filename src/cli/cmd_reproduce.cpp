// qscope reproduce: the paper's figures and numbers from one command (see figures/reproduce.h),
// computed in-process through src/experiment.
#include <cstdio>

#include "cli/command.h"
#include "cli/common.h"
#include "figures/reproduce.h"
#include "store/atomic_file.h"

namespace qscope::cli {
namespace {

struct ReproduceArgs {
  std::string profile = "quick";
  std::string out;
  int threads = 0;
  bool figures_only = false;
};

void RunReproduce(const ReproduceArgs& a) {
  figures::ReproduceOptions o;
  if (!figures::FindProfile(a.profile, &o.profile)) {
    throw UsageError("--profile", a.profile, "unknown profile (quick, paper)");
  }
  if (a.out.empty()) throw UsageError("--out is required");
  if (a.threads < 0) throw UsageError("--threads", std::to_string(a.threads), "must be >= 0");
  try {
    MakeDirectories(a.out);
  } catch (const StoreError& e) {
    throw UsageError("--out", a.out, e.what());
  }
  RequireWritableFile("--out", a.out + "/results.md");
  o.out_dir = a.out;
  o.threads = a.threads;
  o.figures_only = a.figures_only;
  o.log = PrintProgressLine;
  const auto files = figures::Reproduce(o);
  std::printf("reproduce (%s): wrote %zu files under %s, see %s/results.md\n", a.profile.c_str(),
              files.size(), a.out.c_str(), a.out.c_str());
}

const CommandRegistrar kRegistrar("reproduce", [](CLI::App& app) {
  auto a = std::make_shared<ReproduceArgs>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      "Run everything the paper's figures need, then write the figures and results.md (resumable)");
  cmd->add_option("--profile", a->profile, "quick (minutes) or paper (the paper's sizes)")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Output directory (runs/, data/, figures/, results.md)")
      ->required();
  cmd->add_option("--threads", a->threads, "Worker threads (0 = all cores)")->capture_default_str();
  cmd->add_flag("--figures-only", a->figures_only,
                "Only redraw figures and results.md from what --out holds");
  cmd->callback([a] { RunReproduce(*a); });
});

}  // namespace
}  // namespace qscope::cli
