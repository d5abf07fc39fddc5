// The numeric subcommands end to end: outputs, reference agreement, and bad input.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "store/atomic_file.h"
#include "store/npy.h"
#include "support/csv.h"
#include "support/run_command.h"
#include "support/temp_dir.h"

using qscope::test::ReadCsv;
using qscope::test::ReferencePath;
using qscope::test::RunQscope;
using qscope::test::TempDir;

TEST_CASE("slice writes the reference anti-angle slice", "[cli][slice]") {
  TempDir dir;
  const auto r = RunQscope(
      "slice --policy anti-angle --sweep theta --points 1001 "
      "--fix x=0,x_dot=0,theta_dot=0 --out " +
      dir.File("s.csv"));
  REQUIRE(r.exit_code == 0);
  const auto ours = ReadCsv(dir.File("s.csv"));
  const auto ref = ReadCsv(ReferencePath("qslice_antiangle_x0_xd0_td0.csv"));
  REQUIRE(ours.names == std::vector<std::string>{"theta", "q_left", "q_right"});
  REQUIRE(ours.rows.size() == ref.rows.size());
  for (size_t i = 0; i < ref.rows.size(); ++i) {
    REQUIRE(ours.rows[i][0] == ref.rows[i][0]);
    REQUIRE(std::abs(ours.rows[i][1] - ref.rows[i][1]) <= 1e-9);
    REQUIRE(std::abs(ours.rows[i][2] - ref.rows[i][2]) <= 1e-9);
  }
}

TEST_CASE("slice sweeps other variables, ranges and epsilon-greedy with errors", "[cli][slice]") {
  TempDir dir;
  auto r = RunQscope(
      "slice --policy left --sweep x_dot --points 11 --range -1:1 --fix x=0.5 "
      "--horizon 100 --gamma 0.9 --epsilon 0.1 --samples 4 --out " +
      dir.File("e.csv"));
  REQUIRE(r.exit_code == 0);
  const auto csv = ReadCsv(dir.File("e.csv"));
  REQUIRE(csv.names ==
          std::vector<std::string>{"x_dot", "q_left", "q_right", "q_left_sem", "q_right_sem"});
  REQUIRE(csv.rows.size() == 11);
  CHECK(csv.rows.front()[0] == -1.0);
  CHECK(csv.rows.back()[0] == 1.0);
  for (const auto& row : csv.rows) {
    CHECK(row[1] > 0);
    CHECK(row[1] <= 10.0 + 1e-9);  // at most sum of 0.9^k
  }
}

TEST_CASE("bad slice input: one line naming the flag, exit 2, no output file", "[cli][slice]") {
  TempDir dir;
  const std::string out = dir.File("bad.csv");
  struct Case {
    std::string args, needle;
  };
  const Case cases[] = {
      {"--policy sideways", "--policy sideways"},
      {"--fix x=0,y=1", "--fix"},
      {"--fix x=zero", "--fix"},
      {"--fix theta=0.1", "swept variable"},
      {"--points 1", "--points 1"},
      {"--range 0.1:-0.1", "--range 0.1:-0.1"},
      {"--range 0.1:0.1", "--range"},
      {"--range abc", "--range"},
      {"--horizon 0", "--horizon 0"},
      {"--horizon -5", "--horizon -5"},
      {"--gamma 1.5", "--gamma 1.5"},
      {"--gamma 0", "--gamma 0"},
      {"--epsilon 2", "--epsilon 2"},
      {"--epsilon -0.1", "--epsilon -0.1"},
      {"--sweep phi", "--sweep phi"},
      {"--points ten", "--points"},
  };
  for (const Case& c : cases) {
    INFO(c.args);
    const std::string points = c.args.find("--points") == std::string::npos ? "--points 11 " : "";
    const auto r = RunQscope("slice " + points + c.args + " --out " + out);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(c.needle) != std::string::npos);
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
    CHECK_FALSE(qscope::PathExists(out));
  }
  const auto r = RunQscope("slice --points 11 --out " + dir.File("no/such/dir/x.csv"));
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("--out") != std::string::npos);
}

TEST_CASE("eval prints a summary and JSON", "[cli][eval]") {
  auto r = RunQscope("eval --policy anti-angle --episodes 50 --max-steps 500 --json");
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("\"mean_return\"") != std::string::npos);
  CHECK(r.output.find("\"successful\"") != std::string::npos);
  r = RunQscope("eval --policy left --episodes 20");
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("successful      no") != std::string::npos);
  r = RunQscope("eval --policy up");
  CHECK(r.exit_code == 2);
  r = RunQscope("eval --episodes 0");
  CHECK(r.exit_code == 2);
}

TEST_CASE("dataset: same seed gives the same bytes, in a loadable layout", "[cli][dataset]") {
  TempDir dir;
  REQUIRE(RunQscope("dataset --seed 3 --size 2000 --out " + dir.File("a")).exit_code == 0);
  REQUIRE(RunQscope("dataset --seed 3 --size 2000 --out " + dir.File("b")).exit_code == 0);
  REQUIRE(RunQscope("dataset --seed 4 --size 2000 --out " + dir.File("c")).exit_code == 0);
  for (const char* f :
       {"states.npy", "actions.npy", "rewards.npy", "next_states.npy", "terminated.npy",
        "truncated.npy", "episodes.npy", "steps.npy", "dataset.json"}) {
    INFO(f);
    CHECK(qscope::ReadFile(dir.File("a/") + f) == qscope::ReadFile(dir.File("b/") + f));
  }
  CHECK(qscope::ReadFile(dir.File("a/actions.npy")) != qscope::ReadFile(dir.File("c/actions.npy")));
  const auto states = qscope::ReadNpyChecked<double>(dir.File("a/states.npy"), {2000, 4});
  CHECK(states.size() == 8000);
  CHECK(RunQscope("dataset --size 0 --out " + dir.File("d")).exit_code == 2);
}

TEST_CASE("unknown subcommands and flags exit 2", "[cli]") {
  CHECK(RunQscope("frobnicate").exit_code == 2);
  CHECK(RunQscope("slice --frobnicate 3 --out x.csv").exit_code == 2);
  CHECK(RunQscope("--help").exit_code == 0);
}
