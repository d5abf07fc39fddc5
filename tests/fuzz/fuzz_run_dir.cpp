// libFuzzer harness of the run-directory loader (store/run_dir.h, store/dataset_io.h): one input
// replaces one file of a real run and the readers of that file run over it.
//
// At start the harness copies a trimmed run (run.json, the data set, iteration 0000 and
// retrain/0000/seed_0000 of QSCOPE_FUZZ_RUN, default: the bundled assets/default_run) into a
// temporary directory. Byte 0 of an input picks the file (kFiles[byte % size]); the rest is its
// new content. The file is restored after each input.
//
// Checked on every input, beyond "no crash, no sanitizer report, no hang": the readers either
// succeed or throw StoreError naming a file of the run (never another exception); what they
// accept is finite and in range (every weight, target and curve value; the counts of run.json).
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "store/atomic_file.h"
#include "store/dataset_io.h"
#include "store/run_dir.h"

namespace {

namespace fs = std::filesystem;
using namespace qscope;

#define Require(ok)                                                                          \
  do {                                                                                       \
    if (!(ok)) {                                                                             \
      std::fprintf(stderr, "fuzz_run_dir: invariant broken: %s (line %d)\n", #ok, __LINE__); \
      std::abort();                                                                          \
    }                                                                                        \
  } while (0)

// Files an input may replace (paths inside the run). Keep the order: seeds name them by index.
const char* const kFiles[] = {
    "run.json",                             // 0
    "dataset/dataset.json",                 // 1
    "dataset/states.npy",                   // 2
    "dataset/actions.npy",                  // 3
    "iterations/0000/iteration.json",       // 4
    "iterations/0000/net_w1.npy",           // 5
    "iterations/0000/net_b2.npy",           // 6
    "iterations/0000/targets.npy",          // 7
    "iterations/0000/train_curve.npy",      // 8
    "retrain/0000/seed_0000/retrain.json",  // 9
    "retrain/0000/seed_0000/net_w2.npy",    // 10
};
constexpr size_t kNumFiles = sizeof(kFiles) / sizeof(kFiles[0]);

std::string g_run;                     // the trimmed copy
std::vector<std::string> g_originals;  // kFiles' original bytes

void CopyTrimmedRun(const fs::path& from, const fs::path& to) {
  fs::create_directories(to / "iterations");
  fs::create_directories(to / "retrain/0000");
  fs::copy(from / "run.json", to / "run.json");
  fs::copy(from / "dataset", to / "dataset", fs::copy_options::recursive);
  fs::copy(from / "iterations/0000", to / "iterations/0000", fs::copy_options::recursive);
  fs::copy(from / "retrain/0000/seed_0000", to / "retrain/0000/seed_0000",
           fs::copy_options::recursive);
}

void CheckFinite(const std::vector<float>& v) {
  for (float x : v) Require(std::isfinite(x));
}
void CheckFinite(const std::vector<double>& v) {
  for (double x : v) Require(std::isfinite(x));
}
void CheckFit(const FitRecord& f, int hidden) {
  Require(f.net.hidden == hidden && f.net.IsConsistent());
  CheckFinite(f.net.w1);
  CheckFinite(f.net.b1);
  CheckFinite(f.net.w2);
  Require(std::isfinite(f.net.b2));
  Require(static_cast<int>(f.train_curve.size()) == f.epochs);
  CheckFinite(f.train_curve);
  CheckFinite(f.val_curve);
  Require(f.best_epoch >= 0 && f.best_epoch <= f.epochs);
}

// The readers of file `which`, as the programs call them.
void ReadAll(size_t which) {
  const RunDirectory run(g_run);
  const RunConfig& c = run.config();
  Require(c.iterations >= 1 && c.iterations <= RunLimits::kMaxIterations);
  Require(c.fit.hidden >= 1 && c.fit.hidden <= RunLimits::kMaxHidden);
  Require(c.fit.adam.learning_rate > 0 && std::isfinite(c.fit.adam.learning_rate));
  Require(c.gamma > 0 && c.gamma <= 1);
  if (which >= 1 && which <= 3) {
    const TransitionDataset d = run.ReadDataset();
    Require(static_cast<int>(d.size()) == c.dataset_size);
  }
  if (which == 0 || (which >= 4 && which <= 8)) {
    const int n = run.CountCompleteIterations();
    for (int i = 0; i < n; ++i) {
      const IterationRecord r = run.ReadIteration(i);
      CheckFit(r.fit, c.fit.hidden);
      CheckFinite(r.targets);
    }
  }
  if (which == 0 || which >= 9) {
    for (const RetrainRecord& r : run.ListRetrains()) CheckFit(r.fit, c.fit.hidden);
  }
}

// Plain writes: WriteFileAtomic's fsync would make every execution wait for the disk.
void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* env = std::getenv("QSCOPE_FUZZ_RUN");
  const fs::path from = env ? env : QSCOPE_FUZZ_DEFAULT_RUN;
  // TMPDIR=/dev/shm keeps the two file writes per input off the disk's file system
  const char* tmp = std::getenv("TMPDIR");
  std::string tmpl = std::string(tmp && *tmp ? tmp : "/tmp") + "/qscope-fuzz-run-XXXXXX";
  if (!::mkdtemp(tmpl.data())) std::abort();
  g_run = tmpl + "/run";
  CopyTrimmedRun(from, g_run);
  for (const char* f : kFiles) g_originals.push_back(ReadFile(g_run + "/" + f));
  ReadAll(0);  // the unmodified run must load
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const size_t which = data[0] % kNumFiles;
  const std::string path = g_run + "/" + kFiles[which];
  WriteBytes(path, std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  try {
    ReadAll(which);
  } catch (const StoreError& e) {
    Require(std::string(e.what()).rfind(g_run + "/", 0) == 0);
  }
  WriteBytes(path, g_originals[which]);
  return 0;
}
