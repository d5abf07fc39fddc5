// Rollout throughput benchmarks (issue figures: raw dynamics, rollouts under a 5-64-1 greedy
// net, a 10,000-point theta slice, a 200,000-point anti-angle slice). Rates are reported as
// state-steps per second ("items_per_second"); run with --benchmark_repetitions=5
// --benchmark_report_aggregates_only=true for medians.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "core/cartpole_step.h"
#include "core/parallel.h"
#include "core/policy.h"
#include "core/qnet_kernel.h"
#include "core/rng.h"
#include "core/rollout.h"
#include "core/slice.h"
#include "core/trig.h"

namespace qscope {
namespace {

// A 5-64-1 net whose greedy policy is the balancing controller
// a = 1 iff theta + 0.3 theta_dot + 0.02 x + 0.1 x_dot > 0 (one action-dependent unit), plus 63
// random units that cost the same to evaluate but add equally to both actions.
QNetWeights BalancingNet() {
  QNetWeights net;
  net.hidden = 64;
  Rng rng(1234);
  const float u[4] = {0.02f, 0.1f, 1.0f, 0.3f};
  for (int j = 0; j < 64; ++j) {
    for (int i = 0; i < 4; ++i) {
      net.w1.push_back(j == 0 ? 100.0f * u[i] : 0.3f * (2 * rng.UniformFloat() - 1));
    }
    net.w1.push_back(j == 0 ? 1000.0f : 0.0f);  // action weight
    net.b1.push_back(j == 0 ? -1000.0f : 0.1f * (2 * rng.UniformFloat() - 1));
    net.w2.push_back(j == 0 ? 1.0f : 0.01f * (2 * rng.UniformFloat() - 1));
  }
  net.b2 = 0.5f;
  return net;
}

std::vector<CartPoleState> BalancedStarts(int n, uint64_t seed) {
  std::vector<CartPoleState> s(n);
  Rng rng(seed);
  for (auto& st : s)
    st = {rng.Uniform(-0.05, 0.05), rng.Uniform(-0.05, 0.05), rng.Uniform(-0.05, 0.05),
          rng.Uniform(-0.05, 0.05)};
  return s;
}

// Raw batched dynamics: 10,000 states x 1,000 steps, no termination, split over all cores
// (the numpy peer's workload). Actions come from the balancing controller of BalancingNet() so
// states stay in the region rollouts visit; open-loop actions let the pole spin to angles
// where libm's sin/cos take slower argument-reduction paths (measured about 2x slower).
void BM_RawDynamics(benchmark::State& state) {
  const int n = 10000, steps = 1000;
  const auto starts = BalancedStarts(n, 1);
  std::vector<double> x(n), xd(n), th(n), thd(n), sn(n), cs(n);
  std::vector<uint8_t> actions(n);
  const int threads = ResolveThreadCount(static_cast<int>(state.range(0)));
  const TrigMode trig = static_cast<TrigMode>(state.range(1));
  for (auto _ : state) {
    for (int i = 0; i < n; ++i) {
      x[i] = starts[i].x;
      xd[i] = starts[i].x_dot;
      th[i] = starts[i].theta;
      thd[i] = starts[i].theta_dot;
    }
    const int chunks = 20;
    ParallelFor(chunks, threads, [&](int c) {
      const int b = c * n / chunks, e = (c + 1) * n / chunks;
      for (int k = 0; k < steps; ++k) {
        for (int i = b; i < e; ++i) {
          actions[i] = th[i] + 0.3 * thd[i] + 0.02 * x[i] + 0.1 * xd[i] > 0 ? 1 : 0;
        }
        SinCosBatch(trig, e - b, &th[b], &sn[b], &cs[b]);
        StepBatchWithTrig(e - b, &x[b], &xd[b], &th[b], &thd[b], &actions[b], &sn[b], &cs[b]);
      }
    });
    benchmark::DoNotOptimize(x.data());
  }
  state.SetItemsProcessed(state.iterations() * int64_t{n} * steps);
}
BENCHMARK(BM_RawDynamics)
    ->ArgsProduct({{1, 0}, {0, 1}})
    ->ArgNames({"threads", "simd"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Rollouts under the greedy 5-64-1 net from reset-like starts (the balancing policy keeps
// nearly every lane alive for the whole horizon).
void BM_RolloutGreedyNet(benchmark::State& state) {
  GreedyNetPolicy policy(BalancingNet());
  const auto starts = BalancedStarts(4000, 2);
  std::vector<RolloutLane> lanes;
  for (const auto& s : starts) lanes.push_back({s, -1});
  RolloutOptions opt;
  opt.horizon = 1000;
  opt.num_threads = static_cast<int>(state.range(0));
  opt.trig = static_cast<TrigMode>(state.range(1));
  std::vector<RolloutOutcome> out;
  int64_t steps = 0;
  for (auto _ : state) {
    RunRollouts(policy, lanes, opt, &out);
    steps += CountSteps(out);
  }
  state.SetItemsProcessed(steps);
  state.counters["mean_steps"] = static_cast<double>(CountSteps(out)) / lanes.size();
}
BENCHMARK(BM_RolloutGreedyNet)
    ->ArgsProduct({{1, 0}, {0, 1}})
    ->ArgNames({"threads", "simd"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Times a theta slice of `points` start states, both first actions, K = 1000; the trig mode
// is the benchmark's argument.
void RunSliceBenchmark(benchmark::State& state, const Policy& policy, int points) {
  SliceSpec spec;
  spec.points = points;
  const auto starts = SliceStarts(spec);
  QValueOptions opt;
  opt.trig = static_cast<TrigMode>(state.range(0));
  int64_t steps = 0;
  for (auto _ : state) {
    const QValues q = ComputeQValues(policy, starts, opt);
    steps += q.total_steps;
    benchmark::DoNotOptimize(q.q_left.data());
  }
  state.SetItemsProcessed(steps);
}

// The explorer's and the figures' workload: a 10,000-point theta slice under the greedy net
// (target <= 0.4 s).
void BM_SliceGreedyNet10k(benchmark::State& state) {
  RunSliceBenchmark(state, GreedyNetPolicy(BalancingNet()), 10000);
}
BENCHMARK(BM_SliceGreedyNet10k)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("simd")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// 200,000-point anti-angle theta slice (the numpy peer comparison, in-process part).
void BM_SliceAntiAngle200k(benchmark::State& state) {
  RunSliceBenchmark(state, AntiAnglePolicy{}, 200000);
}
BENCHMARK(BM_SliceAntiAngle200k)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("simd")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The fast Q kernel alone: both actions for 4,096 observations.
void BM_QKernel(benchmark::State& state) {
  const QNetWeights net = BalancingNet();
  const int n = 4096;
  std::vector<float> x(n, 0.01f), xd(n, -0.02f), th(n, 0.03f), thd(n, 0.1f), q0(n), q1(n);
  for (auto _ : state) {
    EvaluateQBothActions(net, n, x.data(), xd.data(), th.data(), thd.data(), q0.data(), q1.data());
    benchmark::DoNotOptimize(q0.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_QKernel);

}  // namespace
}  // namespace qscope

BENCHMARK_MAIN();
