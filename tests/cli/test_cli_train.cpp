// qscope train / retrain / merge end to end on tiny settings: the command-line paths (resume
// with the settings of run.json, shards + merge equal one machine), damaged files and bad flags
// give one named error. The library behaviour itself is tested in tests/experiment.
#include <catch2/catch.hpp>
#include <filesystem>

#include "store/atomic_file.h"
#include "store/run_dir.h"
#include "support/run_command.h"
#include "support/same_files.h"
#include "support/temp_dir.h"

using qscope::ReadFile;
using qscope::test::RequireSameFiles;
using qscope::test::RunQscope;
using qscope::test::TempDir;
namespace fs = std::filesystem;

namespace {

const std::string kTiny =
    " --dataset-size 400 --horizon 50 --eval-episodes 20 --eval-max-steps 300 --max-epochs 40 "
    "--quiet";

int CountFiles(const std::string& dir) {
  int n = 0;
  for (const auto& it : fs::recursive_directory_iterator(dir)) n += it.is_regular_file();
  return n;
}

}  // namespace

TEST_CASE("train: resume after interruption is bit-identical to an uninterrupted run",
          "[cli][train]") {
  TempDir dir;
  const std::string a = dir.File("a"), b = dir.File("b");
  auto r = RunQscope("train --algo bsf-real --iterations 4 --run " + a + kTiny);
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("4/4 iterations complete") != std::string::npos);
  // interrupted after 2 iterations, then iteration 2 half-written (no completion marker), as
  // a kill -9 between its files would leave it
  r = RunQscope("train --algo bsf-real --iterations 4 --stop-after 2 --run " + b + kTiny);
  REQUIRE(r.exit_code == 0);
  r = RunQscope("train --algo bsf-real --iterations 4 --stop-after 1 --run " + b +
                " --resume --threads 1" + kTiny);
  REQUIRE(r.exit_code == 0);
  fs::remove(b + "/iterations/0002/iteration.json");
  fs::remove(b + "/iterations/0002/val_curve.npy");
  r = RunQscope("train --run " + b + " --resume");  // settings from run.json
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("resuming after iteration 1") != std::string::npos);
  RequireSameFiles(a, b);
  RequireSameFiles(b, a);
  // the run serves slice/eval policies
  r = RunQscope("eval --run " + a + " --iteration 3 --episodes 5 --max-steps 100 --json");
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("greedy-net") != std::string::npos);
  r = RunQscope("slice --run " + a + " --iteration 1 --sweep theta --points 5 --horizon 20 --out " +
                dir.File("s.csv"));
  REQUIRE(r.exit_code == 0);
}

// resume of every algorithm and warm start's effect are library behaviour
// (tests/experiment/test_train.cpp); here: the flags reach the run
TEST_CASE("train flags reach the run: bsf fits a model, --warm-start is recorded", "[cli][train]") {
  TempDir dir;
  REQUIRE(RunQscope("train --algo bsf --iterations 1 --run " + dir.File("bsf") + kTiny).exit_code ==
          0);
  CHECK(fs::exists(dir.File("bsf/model/model.json")));
  REQUIRE(RunQscope("train --algo nfq --iterations 1 --warm-start --hidden 16 --seed 7 --run " +
                    dir.File("warm") + kTiny)
              .exit_code == 0);
  CHECK_FALSE(fs::exists(dir.File("warm/model")));
  const qscope::RunConfig c = qscope::RunDirectory(dir.File("warm")).config();
  CHECK(c.warm_start);
  CHECK(c.fit.hidden == 16);
  CHECK(c.seed == 7);
  CHECK(c.dataset_size == 400);
  CHECK(c.eval_max_steps == 300);
}

TEST_CASE("train --seeds with shards and merge equals the single-machine study",
          "[cli][train][merge]") {
  TempDir dir;
  const std::string common = " --algo nfq --iterations 2 --seeds 3-5" + kTiny;
  REQUIRE(RunQscope("train" + common + " --run " + dir.File("one")).exit_code == 0);
  REQUIRE(RunQscope("train" + common + " --shard 1/2 --run " + dir.File("p1")).exit_code == 0);
  REQUIRE(RunQscope("train" + common + " --shard 2/2 --run " + dir.File("p2")).exit_code == 0);
  CHECK(fs::exists(dir.File("p1/seed_0003")));
  CHECK_FALSE(fs::exists(dir.File("p1/seed_0004")));
  const auto r =
      RunQscope("merge --out " + dir.File("merged") + " " + dir.File("p2") + " " + dir.File("p1"));
  REQUIRE(r.exit_code == 0);
  RequireSameFiles(dir.File("one"), dir.File("merged"));
  RequireSameFiles(dir.File("merged"), dir.File("one"));
  CHECK(ReadFile(dir.File("merged/study.csv")).find("\n5,nfq,2,2,") != std::string::npos);
}

TEST_CASE("retrain shards + merge equal one retrain job, and retrain resumes",
          "[cli][retrain][merge]") {
  TempDir dir;
  const std::string run = dir.File("run");
  REQUIRE(RunQscope("train --algo bsf-real --iterations 3 --run " + run + kTiny).exit_code == 0);
  // parts run on copies of the run, as on separate machines
  fs::copy(run, dir.File("c1"), fs::copy_options::recursive);
  fs::copy(run, dir.File("c2"), fs::copy_options::recursive);
  fs::copy(run, dir.File("single"), fs::copy_options::recursive);
  REQUIRE(RunQscope("retrain --run " + dir.File("single") + " --iterations 1-2 --seeds 3 --quiet")
              .exit_code == 0);
  REQUIRE(RunQscope("retrain --run " + dir.File("c1") +
                    " --iterations 1-2 --seeds 3 --shard 1/2 --quiet")
              .exit_code == 0);
  REQUIRE(RunQscope("retrain --run " + dir.File("c2") +
                    " --iterations 1-2 --seeds 3 --shard 2/2 --quiet")
              .exit_code == 0);
  auto r =
      RunQscope("merge --out " + dir.File("merged") + " " + dir.File("c1") + " " + dir.File("c2"));
  REQUIRE(r.exit_code == 0);
  CHECK(ReadFile(dir.File("merged/retrain.csv")) == ReadFile(dir.File("single/retrain.csv")));
  RequireSameFiles(dir.File("single/retrain"), dir.File("merged/retrain"));
  CHECK(CountFiles(dir.File("merged/retrain")) == 6 * 7);  // net (4), curves (2), retrain.json
  // a second run of the same job finds everything done
  r = RunQscope("retrain --run " + dir.File("single") + " --iterations 1-2 --seeds 3");
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("6 of 6 tasks already done") != std::string::npos);
  // a retrained net serves as a policy
  r = RunQscope("eval --run " + dir.File("single") +
                " --iteration 2 --retrain-seed 1 --episodes 3 --max-steps 50");
  CHECK(r.exit_code == 0);
}

TEST_CASE("bad train/retrain/merge input: one line naming the flag or file", "[cli][train]") {
  TempDir dir;
  const std::string run = dir.File("run");
  REQUIRE(RunQscope("train --algo nfq --iterations 2 --run " + run + kTiny).exit_code == 0);
  struct Case {
    std::string args, needle;
    int code;
  };
  const Case cases[] = {
      {"train --algo dqn --run " + dir.File("x"), "--algo dqn", 2},
      {"train --run " + dir.File("x"), "--algo", 2},
      {"train --algo nfq --iterations 0 --run " + dir.File("x"), "--iterations 0", 2},
      {"train --algo nfq --gamma 1.5 --run " + dir.File("x"), "--gamma", 2},
      {"train --algo nfq --seeds 0-2 --shard 3/2 --run " + dir.File("x"), "--shard 3/2", 2},
      {"train --algo nfq --shard 1/2 --run " + dir.File("x"), "--shard", 2},
      {"train --algo nfq --seeds 5-1 --run " + dir.File("x"), "--seeds 5-1", 2},
      {"train --algo nfq --iterations 2 --run " + run + kTiny, "--resume", 2},
      {"train --algo bsf --iterations 2 --resume --run " + run + kTiny, "algorithm", 2},
      {"train --algo nfq --run /proc/qscope-no", "--run /proc/qscope-no", 2},
      {"retrain --run " + run + " --iterations 5 --seeds 2", "--iterations 5", 2},
      {"retrain --run " + dir.File("nope") + " --iterations 1", "--run", 2},
      {"retrain --run " + run + " --iterations 1 --seeds 0", "--seeds 0", 2},
      {"eval --run " + run + " --iteration 7", "--iteration 7", 2},
      {"eval --run " + run, "--iteration", 2},
      {"eval --iteration 1", "--run", 2},
      {"merge --out " + dir.File("m") + " " + dir.File("nope"), "nope", 2},
  };
  for (const auto& c : cases) {
    INFO(c.args);
    const auto r = RunQscope(c.args);
    INFO(r.output);
    CHECK(r.exit_code == c.code);
    CHECK(r.output.find(c.needle) != std::string::npos);
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
  }
  CHECK_FALSE(fs::exists(dir.File("x/run.json")));
  // a damaged file in the run: resume stops with the file's name, and nothing saved is lost
  const std::string npy = run + "/iterations/0001/net_w1.npy";
  const std::string bytes = ReadFile(npy);
  qscope::WriteFileAtomic(npy, bytes.substr(0, 40));
  const auto r = RunQscope("train --run " + run + " --resume");
  CHECK(r.exit_code == 1);
  CHECK(r.output.find("iterations/0001/net_w1.npy") != std::string::npos);
  CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
  CHECK(fs::exists(run + "/iterations/0000/iteration.json"));
  CHECK(fs::exists(run + "/iterations/0001/iteration.json"));
}
