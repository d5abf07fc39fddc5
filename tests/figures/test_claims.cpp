// The claims pipeline end to end on the claims-tiny profile: the model variants' runs, the
// model errors, the sensitivity records, the four results.md sections with their verdicts, the
// claims figures; a second invocation reuses everything and gives the same numbers.
#include <catch2/catch.hpp>
#include <filesystem>
#include <sstream>

#include "store/atomic_file.h"
#include "support/run_command.h"
#include "support/temp_dir.h"

using qscope::test::RunQscope;
using qscope::test::TempDir;

namespace {
size_t CountFiles(const std::string& dir, const std::string& ext) {
  size_t n = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    n += e.path().extension() == ext;
  return n;
}
// A record file without its "run" line (the run's path, which differs between the two DIRs).
std::string WithoutRunPath(const std::string& text) {
  std::string out, line;
  std::istringstream in(text);
  while (std::getline(in, line))
    if (line.find("\"run\": ") == std::string::npos) out += line + "\n";
  return out;
}
std::string Claims(const std::string& results) {
  const size_t from = results.find("# The paper's claims");
  return results.substr(from, results.find("This invocation") - from);
}
}  // namespace

TEST_CASE("reproduce --profile claims-tiny measures every claim, resumably", "[figures][claims]") {
  TempDir dir;
  const auto r = RunQscope("reproduce --profile claims-tiny --threads 2 --out " + dir.path());
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  // the variants' runs record their model
  const std::string paper_run = qscope::ReadFile(dir.File("runs/bsf-paper/seed_0001/run.json"));
  CHECK(paper_run.find("\"model\": \"paper\"") != std::string::npos);
  const std::string reward_model =
      qscope::ReadFile(dir.File("runs/bsf-delta64-reward/seed_0000/model/model.json"));
  CHECK(reward_model.find("\"variant\": \"delta64-reward\"") != std::string::npos);
  // claim 4's checks: warm-started runs, and runs each on its own data set
  CHECK(qscope::ReadFile(dir.File("runs/bsf-real-warm-start/seed_0001/run.json"))
            .find("\"warm_start\": true") != std::string::npos);
  CHECK(qscope::ReadFile(dir.File("runs/bsf-real-own-dataset/seed_0001/run.json"))
            .find("\"dataset_seed\": 2,") != std::string::npos);
  CHECK(qscope::ReadFile(dir.File("runs/bsf-real-own-dataset/seed_0001/dataset/states.npy")) !=
        qscope::ReadFile(dir.File("runs/bsf-real/seed_0001/dataset/states.npy")));
  // 3 BSF studies x 2 seeds of model errors; 2 iterations x 6 settings x 2 seeds refitted
  CHECK(CountFiles(dir.File("claims/model_error"), ".json") == 6);
  CHECK(CountFiles(dir.File("claims/sensitivity"), ".json") == 24);
  const std::string results = qscope::ReadFile(dir.File("results.md"));
  for (const char* section : {"## Claim 1", "## Claim 2", "## Claim 3", "## Claim 4"})
    CHECK(results.find(section) != std::string::npos);
  CHECK(results.find("| BSF-NFQ, paper model (4 x 5-16-1, learned R) | 2 |") != std::string::npos);
  CHECK(results.find("| best validation loss | mean return |") != std::string::npos);
  CHECK(results.find("| 10 | 200 |") != std::string::npos);  // patience 10, cap 200 rows
  CHECK(results.find("Verdict:") != std::string::npos);
  CHECK(results.find("| real-dyn, warm start (each fit from the previous net) | 2 |") !=
        std::string::npos);
  CHECK(results.find("| real-dyn, own data set per seed (data seed = run seed + 1) | 2 |") !=
        std::string::npos);
  for (const char* f : {"claims_robustness", "claims_correlation", "claims_sensitivity"}) {
    CHECK(std::filesystem::file_size(dir.File(std::string("figures/") + f + ".png")) > 1000);
    CHECK(std::filesystem::file_size(dir.File(std::string("figures/") + f + ".svg")) > 1000);
  }
  // again: every stage finds its work done, the bootstrap intervals are the same bits
  const auto again = RunQscope("reproduce --profile claims-tiny --threads 1 --out " + dir.path());
  REQUIRE(again.exit_code == 0);
  CHECK(again.output.find("refitted") == std::string::npos);
  CHECK(Claims(qscope::ReadFile(dir.File("results.md"))) == Claims(results));
}

TEST_CASE("the sensitivity and model-error stages in shards write the same records as one job",
          "[figures][claims]") {
  TempDir one, two;
  REQUIRE(RunQscope("reproduce --profile claims-tiny --threads 1 --out " + one.path()).exit_code ==
          0);
  const std::string base = "reproduce --profile claims-tiny --threads 1 --out " + two.path();
  REQUIRE(RunQscope(base + " --only train-bsf-real,train-bsf,train-bsf-paper,"
                           "train-bsf-delta64-reward")
              .exit_code == 0);
  for (const char* stage : {"sensitivity", "model-error"}) {
    for (const char* part : {"1/2", "2/2"}) {
      const auto r = RunQscope(base + " --only " + stage + " --shard " + part);
      INFO(r.output);
      REQUIRE(r.exit_code == 0);
    }
  }
  CHECK(CountFiles(two.File("claims/sensitivity"), ".json") == 24);
  CHECK(CountFiles(two.File("claims/model_error"), ".json") == 6);
  for (const char* records : {"claims/sensitivity", "claims/model_error"}) {
    for (const auto& e : std::filesystem::recursive_directory_iterator(one.File(records))) {
      if (!e.is_regular_file()) continue;
      const std::string rel = std::filesystem::relative(e.path(), one.path()).string();
      CHECK(WithoutRunPath(qscope::ReadFile(e.path().string())) ==
            WithoutRunPath(qscope::ReadFile(two.File(rel))));
    }
  }
  // --shard belongs to the sensitivity and model-error stages alone
  CHECK(RunQscope(base + " --only results --shard 1/2").exit_code == 2);
}
