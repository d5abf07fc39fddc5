// Fit benchmarks (issue 14): ms per net-epoch of the lockstep fitter for N = 1, 4, 16, 64, 100
// nets on 1 and 2 threads, against the previous Eigen FitMlp (FitMlpEigen) and the machine's
// FMA peak (bench_fma_peak.cpp), all in the same run. The torch peers and a table with the
// ratios: bench/torch_fit_peer.py --bench build/qscope_bench_fit.
//
// Data: a real iteration's fit. The data set and targets.npy of iteration 3 of the committed
// run (assets/default_run: 20,000 random-policy transitions, BSF-real-dyn Q-targets 0.2..95);
// another with QSCOPE_BENCH_RUN=dir QSCOPE_BENCH_ITERATION=i. The N nets are the seeds of a
// retrain: same targets, seeds 0..N-1.
//
// Times: a fit of E + 1 epochs minus a fit of 1 epoch (the split and set-up cancel), over N E
// net-epochs; no early stopping (patience > epochs). Wall and process CPU time; the machine
// may be shared, so read CPU time beside wall and take medians (3 repetitions).
//
// FLOPs per net-epoch are counted from the kernel's code (lockstep_kernel.h), per float lane:
// FMA 2, add / mul / sub / div / sqrt 1, max / compare / shuffle 0. Per training row
// (I = 5 inputs, Hp = 64 units): forward 2 I Hp + (2 Hp - 16) + 16 (lane sums, TreeSum16 and
// b2), loss 5, dout x 5, backward 2 Hp (w2) + Hp (b1) + I Hp (w1 sums); per step (I + 1) Hp
// gradient products + 15 + 12 per parameter for Adam ((I + 2) Hp lanes and b2); per validation
// row the forward + 3 (double). 23.5 MFLOP per net-epoch for the paper's shape; the textbook
// count (backpropagation without w2 factored out) is 28.7 MFLOP, also reported.
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/cpu_time.h"
#include "core/lockstep_fit.h"
#include "core/nfq.h"
#include "core/train.h"
#include "store/dataset_io.h"
#include "store/npy.h"

namespace qscope {

double FmaPeakGflops(int threads);                               // bench_fma_peak.cpp
double FmaPeakGflopsNow(int threads, int runs, int64_t rounds);  // bench_fma_peak.cpp
double FmaPeakGflopsPerCpuSecond(int threads, int runs);         // bench_fma_peak.cpp

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct Problem {
  Eigen::MatrixXf x;
  std::vector<float> y;
  std::string error;  // non-empty: the run could not be read
};

const Problem& RealIteration() {
  static const Problem p = [] {
    Problem out;
    const char* run_env = std::getenv("QSCOPE_BENCH_RUN");
    const char* it_env = std::getenv("QSCOPE_BENCH_ITERATION");
    const std::string run = run_env ? run_env : QSCOPE_SOURCE_DIR "/assets/default_run";
    const int iteration = it_env ? std::atoi(it_env) : 3;
    char it[16];
    std::snprintf(it, sizeof it, "%04d", iteration);
    try {
      const TransitionDataset d = LoadDataset(run + "/dataset");
      out.x = QNetInputs(d);
      const auto t = ReadNpyChecked<double>(run + "/iterations/" + it + "/targets.npy",
                                            {static_cast<int64_t>(d.size())});
      out.y.assign(t.begin(), t.end());
    } catch (const std::exception& e) {
      out.error = std::string("cannot read the benchmark's iteration: ") + e.what();
    }
    return out;
  }();
  return p;
}

struct FlopCounts {
  double executed, textbook;
};

// FLOPs of one net-epoch (see the header comment).
FlopCounts FlopsPerNetEpoch(int n, const FitOptions& fo, int inputs = 5) {
  const double i = inputs, hp = (fo.hidden + 15) / 16 * 16, h = fo.hidden;
  const double num_val = std::lround(fo.validation_fraction * n), num_train = n - num_val;
  const double steps = std::ceil(num_train / fo.batch_size);
  const double packed = (i + 2) * hp + 1;  // b2's Adam update is scalar
  const double forward = 2 * i * hp + (2 * hp - 16) + 16;
  const double train_row = forward + 5 + i + 2 * hp + hp + i * hp;
  const double step = (i + 1) * hp + 15 + 12 * packed;
  FlopCounts c;
  c.executed = num_train * train_row + steps * step + num_val * (forward + 3);
  const double forward_textbook = 2 * i * h + 2 * h;
  const double train_textbook = forward_textbook + 3 + 2 * h + h + 2 * i * h + h + 1;
  const double params = h * (i + 2) + 1;
  c.textbook = num_train * train_textbook + steps * 12 * params + num_val * (forward_textbook + 3);
  return c;
}

struct Timing {
  double wall, cpu;  // seconds per net-epoch
};

// (fit of 1 + epochs) - (fit of 1) over nets x epochs, for `fit(max_epochs)`.
template <typename Fit>
Timing PerNetEpoch(int nets, int epochs, Fit fit) {
  auto t0 = Clock::now();
  double c0 = ProcessCpuSeconds();
  fit(1);
  const double one = Since(t0), one_cpu = ProcessCpuSeconds() - c0;
  t0 = Clock::now();
  c0 = ProcessCpuSeconds();
  fit(1 + epochs);
  const double many = Since(t0), many_cpu = ProcessCpuSeconds() - c0;
  return {(many - one) / (nets * epochs), (many_cpu - one_cpu) / (nets * epochs)};
}

FitOptions FixedEpochs(int max_epochs) {
  FitOptions fo;
  fo.max_epochs = max_epochs;
  fo.patience = 1 << 30;  // run exactly max_epochs
  return fo;
}

// The previous FitMlp, ms per epoch (median of 3 fits of 30 epochs), measured once.
double EigenMsPerEpoch() {
  static const double ms = [] {
    const Problem& p = RealIteration();
    const Eigen::RowVectorXf y = Eigen::Map<const Eigen::RowVectorXf>(p.y.data(), p.y.size());
    std::vector<double> t;
    for (int rep = 0; rep < 3; ++rep) {
      t.push_back(PerNetEpoch(1, 30, [&](int e) { FitMlpEigen(p.x, y, FixedEpochs(e)); }).wall);
    }
    std::sort(t.begin(), t.end());
    return t[1] * 1e3;
  }();
  return ms;
}

void BM_EigenFitMlp(benchmark::State& state) {
  const Problem& p = RealIteration();
  if (!p.error.empty()) return state.SkipWithError(p.error.c_str());
  const Eigen::RowVectorXf y = Eigen::Map<const Eigen::RowVectorXf>(p.y.data(), p.y.size());
  Timing t{};
  for (auto _ : state) {
    t = PerNetEpoch(1, 30, [&](int e) { FitMlpEigen(p.x, y, FixedEpochs(e)); });
    state.SetIterationTime(t.wall);
  }
  const FlopCounts f = FlopsPerNetEpoch(static_cast<int>(p.y.size()), FitOptions{});
  state.counters["ms_per_net_epoch"] = t.wall * 1e3;
  state.counters["ms_cpu_per_net_epoch"] = t.cpu * 1e3;
  state.counters["GFLOPs_textbook"] = f.textbook / t.wall * 1e-9;
}
BENCHMARK(BM_EigenFitMlp)
    ->UseManualTime()
    ->Iterations(1)
    ->Repetitions(3)
    ->DisplayAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond);

// Args: nets N, threads.
void BM_LockstepFit(benchmark::State& state) {
  const Problem& p = RealIteration();
  if (!p.error.empty()) return state.SkipWithError(p.error.c_str());
  const int nets = static_cast<int>(state.range(0)), threads = static_cast<int>(state.range(1));
  const int epochs = std::max(4, 400 / nets);
  std::vector<FitJob> jobs(nets);
  auto fit = [&](int e) {
    for (int k = 0; k < nets; ++k) {
      jobs[k] = FitJob{p.y, {}, FixedEpochs(e), nullptr};
      jobs[k].options.seed = k;
    }
    benchmark::DoNotOptimize(FitMlps(p.x, jobs, threads).data());
  };
  Timing t{};
  for (auto _ : state) {
    t = PerNetEpoch(nets, epochs, fit);
    state.SetIterationTime(t.wall);
  }
  const FlopCounts f = FlopsPerNetEpoch(static_cast<int>(p.y.size()), FitOptions{});
  const double gflops = f.executed / t.wall * 1e-9;
  const int busy = std::min(threads, nets);
  state.counters["ms_per_net_epoch"] = t.wall * 1e3;
  state.counters["ms_cpu_per_net_epoch"] = t.cpu * 1e3;
  state.counters["GFLOPs"] = gflops;
  state.counters["GFLOPs_textbook"] = f.textbook / t.wall * 1e-9;
  state.counters["peak_GFLOPs"] = FmaPeakGflops(busy);
  state.counters["peak_share"] = gflops / FmaPeakGflops(busy);
  state.counters["x_vs_eigen"] = EigenMsPerEpoch() / (t.wall * 1e3);
}
BENCHMARK(BM_LockstepFit)
    ->ArgNames({"nets", "threads"})
    ->ArgsProduct({{1, 4, 16, 64, 100}, {1, 2}})
    ->UseManualTime()
    ->Iterations(1)
    ->Repetitions(3)
    ->DisplayAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond);

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Scaling from 1 to 2 threads of N nets, against the FMA peak's own scaling in the same run:
// 5 rounds of (peak on 1 thread, fit on 1 thread, peak on 2 threads, fit on 2 threads), so a
// neighbour's load hits both sides alike; medians. On a loaded machine wall-time scaling
// mostly shows the share of the cores the other load leaves; the CPU-time counters do not:
// cpu_growth is the CPU time per net-epoch on 2 threads over that on 1 (above 1: each thread
// runs slower beside the other; nets are split whole, no barriers, so not for want of work),
// peak_cpu_growth the same for the FMA chains (the slowdown the cores give each other
// anyway), cpu_growth_vs_peak their ratio (1: the fit loses no more than the chains do).
void BM_LockstepScaling(benchmark::State& state) {
  const Problem& p = RealIteration();
  if (!p.error.empty()) return state.SkipWithError(p.error.c_str());
  const int nets = static_cast<int>(state.range(0));
  const int epochs = std::max(4, 400 / nets);
  std::vector<FitJob> jobs(nets);
  auto fit_on = [&](int threads) {
    return [&, threads](int e) {
      for (int k = 0; k < nets; ++k) {
        jobs[k] = FitJob{p.y, {}, FixedEpochs(e), nullptr};
        jobs[k].options.seed = k;
      }
      benchmark::DoNotOptimize(FitMlps(p.x, jobs, threads).data());
    };
  };
  std::vector<double> wall1, wall2, cpu1, cpu2, peak1, peak2, peak_cpu1, peak_cpu2;
  for (auto _ : state) {
    for (int round = 0; round < 5; ++round) {
      peak1.push_back(FmaPeakGflopsNow(1, 3, 2'000'000));
      peak_cpu1.push_back(FmaPeakGflopsPerCpuSecond(1, 3));
      const Timing one = PerNetEpoch(nets, epochs, fit_on(1));
      peak2.push_back(FmaPeakGflopsNow(2, 3, 2'000'000));
      peak_cpu2.push_back(FmaPeakGflopsPerCpuSecond(2, 3));
      const Timing two = PerNetEpoch(nets, epochs, fit_on(2));
      wall1.push_back(one.wall);
      cpu1.push_back(one.cpu);
      wall2.push_back(two.wall);
      cpu2.push_back(two.cpu);
    }
    state.SetIterationTime(Median(wall2));
  }
  const double scaling = Median(wall1) / Median(wall2),
               peak_scaling = Median(peak2) / Median(peak1);
  state.counters["ms_per_net_epoch_1t"] = Median(wall1) * 1e3;
  state.counters["ms_per_net_epoch_2t"] = Median(wall2) * 1e3;
  state.counters["ms_cpu_per_net_epoch_1t"] = Median(cpu1) * 1e3;
  state.counters["ms_cpu_per_net_epoch_2t"] = Median(cpu2) * 1e3;
  state.counters["scaling"] = scaling;
  state.counters["peak_scaling"] = peak_scaling;
  state.counters["scaling_vs_peak"] = scaling / peak_scaling;
  const double cpu_growth = Median(cpu2) / Median(cpu1);
  const double peak_cpu_growth = Median(peak_cpu1) / Median(peak_cpu2);
  state.counters["cpu_growth"] = cpu_growth;
  state.counters["peak_cpu_growth"] = peak_cpu_growth;
  state.counters["cpu_growth_vs_peak"] = cpu_growth / peak_cpu_growth;
}
BENCHMARK(BM_LockstepScaling)
    ->ArgNames({"nets"})
    ->Arg(16)
    ->Arg(100)
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// Where an epoch's time goes: each part of the fit on its own, the best of many runs (robust
// to a neighbour's load, so the parts add up to less than a loaded epoch), with its GFLOP/s
// as a share of the 1-thread FMA peak measured the same way. Parts of one net-epoch of the paper's
// shape: 140 gradients of 100 rows (forward, loss, backward), 140 Adam updates, the validation
// forward pass of 6,000 rows, the shuffle of the 14,000 training rows (no FLOPs). Counters: us_*
// per part once, share_* its share of the epoch's sum, peak_* its GFLOP/s over the FMA peak.
void BM_FitPhases(benchmark::State& state) {
  const Problem& p = RealIteration();
  if (!p.error.empty()) return state.SkipWithError(p.error.c_str());
  const FitOptions fo;
  const int n = static_cast<int>(p.y.size());
  std::vector<int> train, val;
  SplitRows(n, fo.validation_fraction, 1, &train, &val);
  const int num_train = static_cast<int>(train.size()), num_val = static_cast<int>(val.size());
  const int b = fo.batch_size, steps = (num_train + b - 1) / b;
  std::vector<float> train_y(num_train), out(num_val);
  for (int k = 0; k < num_train; ++k) train_y[k] = p.y[train[k]];
  Mlp net(5, fo.hidden);
  net.InitGlorotUniform(7);
  FitKernelNet kernel(5, fo.hidden, b, DefaultFitBackend(5));
  kernel.SetNet(net);
  auto best_of = [](int runs, auto&& f) {
    double best = 1e30;
    for (int r = 0; r < runs; ++r) {
      const auto t0 = Clock::now();
      f();
      best = std::min(best, Since(t0));
    }
    return best;
  };
  double gradient = 0, adam = 0, forward = 0, shuffle = 0;
  for (auto _ : state) {
    int start = 0;
    gradient = best_of(2000, [&] {
      const int m = std::min(b, num_train - start);
      benchmark::DoNotOptimize(
          kernel.Gradient(p.x.data(), train.data() + start, train_y.data() + start, m));
      start = (start + b) % (steps * b);
    });
    adam = best_of(2000, [&] { kernel.AdamStep(fo.adam); });
    forward = best_of(200, [&] {
      kernel.Forward(p.x.data(), val.data(), num_val, out.data());
      benchmark::ClobberMemory();
    });
    Rng rng(3);
    shuffle = best_of(200, [&] {
      ShuffleRows(&train, &rng);  // the fitter swaps (column, target) pairs: twice the moves
      benchmark::ClobberMemory();
    });
  }
  const double hp = (fo.hidden + 15) / 16 * 16, in = 5;
  const double fwd_row = 2 * in * hp + (2 * hp - 16) + 16;
  const double gradient_flops = b * (fwd_row + 5 + in + 2 * hp + hp + in * hp) + (in + 1) * hp + 15;
  const double adam_flops = 12 * ((in + 2) * hp + 1), forward_flops = num_val * fwd_row;
  // the peak measured as the parts are: the best of many short runs (30,000 rounds: ~0.1 ms)
  const double peak = FmaPeakGflopsNow(1, 300, 30'000) * 1e9;
  state.counters["peak_GFLOPs"] = peak * 1e-9;
  const double epoch = steps * (gradient + adam) + forward + shuffle;
  state.SetIterationTime(epoch);
  state.counters["us_gradient"] = gradient * 1e6;
  state.counters["us_adam"] = adam * 1e6;
  state.counters["us_val_forward"] = forward * 1e6;
  state.counters["us_shuffle"] = shuffle * 1e6;
  state.counters["share_gradient"] = steps * gradient / epoch;
  state.counters["share_adam"] = steps * adam / epoch;
  state.counters["share_val_forward"] = forward / epoch;
  state.counters["share_shuffle"] = shuffle / epoch;
  state.counters["peak_gradient"] = gradient_flops / gradient / peak;
  state.counters["peak_adam"] = adam_flops / adam / peak;
  state.counters["peak_val_forward"] = forward_flops / forward / peak;
  state.counters["ms_per_net_epoch_sum"] = epoch * 1e3;
  state.counters["peak_epoch_sum"] = FlopsPerNetEpoch(n, fo).executed / epoch / peak;
}
BENCHMARK(BM_FitPhases)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

// One full fit as the paper runs it (early stopping, patience 50): epochs and seconds.
void BM_FullFit(benchmark::State& state) {
  const Problem& p = RealIteration();
  if (!p.error.empty()) return state.SkipWithError(p.error.c_str());
  int epochs = 0;
  double cpu = 0;
  for (auto _ : state) {
    const double c0 = ProcessCpuSeconds();
    const FitJob job{p.y, {}, FitOptions{}, nullptr};
    const FitResult r = FitMlps(p.x, std::span<const FitJob>(&job, 1), 1)[0];
    cpu = ProcessCpuSeconds() - c0;
    epochs = r.epochs;
  }
  state.counters["epochs"] = epochs;
  state.counters["s_cpu"] = cpu;
}
BENCHMARK(BM_FullFit)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace qscope

BENCHMARK_MAIN();
