// The machine's fp32 FMA peak, the yardstick of the fit kernel (bench_fit.cpp): independent
// FMA chains on zmm registers (ymm with AVX2 only, scalar otherwise), enough chains to cover
// the FMA latency on both FMA pipes, on 1 and 2 threads. Counter GFLOPs: 2 flops per lane and
// FMA, summed over threads, per second of wall time.
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#if defined(__AVX512F__) || defined(__FMA__)
#include <immintrin.h>
#endif

namespace qscope {
namespace {

constexpr int kChains = 24;  // >= 2 pipes x 4 cycles latency, with room for loop overhead

#if defined(__AVX512F__)
constexpr int kLanes = 16;
// `rounds` x kChains FMAs of 16 lanes; the result keeps the compiler from dropping the loop.
__attribute__((noinline)) float FmaChains(int64_t rounds, float seed) {
  __m512 acc[kChains];
  for (int k = 0; k < kChains; ++k) acc[k] = _mm512_set1_ps(seed + k);
  const __m512 a = _mm512_set1_ps(0.999f), b = _mm512_set1_ps(1e-3f);
  for (int64_t r = 0; r < rounds; ++r) {
#pragma GCC unroll 24
    for (int k = 0; k < kChains; ++k) acc[k] = _mm512_fmadd_ps(acc[k], a, b);
  }
  __m512 s = acc[0];
  for (int k = 1; k < kChains; ++k) s = _mm512_add_ps(s, acc[k]);
  alignas(64) float lanes[16];
  _mm512_store_ps(lanes, s);
  float t = 0;
  for (float v : lanes) t += v;
  return t;
}
#elif defined(__FMA__)
constexpr int kLanes = 8;
__attribute__((noinline)) float FmaChains(int64_t rounds, float seed) {
  __m256 acc[kChains];
  for (int k = 0; k < kChains; ++k) acc[k] = _mm256_set1_ps(seed + k);
  const __m256 a = _mm256_set1_ps(0.999f), b = _mm256_set1_ps(1e-3f);
  for (int64_t r = 0; r < rounds; ++r) {
#pragma GCC unroll 24
    for (int k = 0; k < kChains; ++k) acc[k] = _mm256_fmadd_ps(acc[k], a, b);
  }
  alignas(32) float lanes[8];
  __m256 s = acc[0];
  for (int k = 1; k < kChains; ++k) s = _mm256_add_ps(s, acc[k]);
  _mm256_store_ps(lanes, s);
  float t = 0;
  for (float v : lanes) t += v;
  return t;
}
#else
constexpr int kLanes = 1;
__attribute__((noinline)) float FmaChains(int64_t rounds, float seed) {
  float acc[kChains];
  for (int k = 0; k < kChains; ++k) acc[k] = seed + k;
  for (int64_t r = 0; r < rounds; ++r) {
    for (int k = 0; k < kChains; ++k) acc[k] = acc[k] * 0.999f + 1e-3f;
  }
  float t = 0;
  for (float v : acc) t += v;
  return t;
}
#endif

constexpr double kFlopsPerRound = 2.0 * kLanes * kChains;

void BM_FmaPeak(benchmark::State& state) {
  const int64_t rounds = 4'000'000;
  double flops = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(FmaChains(rounds, 1.0f + state.thread_index()));
    flops += kFlopsPerRound * rounds;
  }
  state.counters["GFLOPs"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsRate);
  state.counters["lanes"] = kLanes;
}
BENCHMARK(BM_FmaPeak)->Threads(1)->Threads(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

// The peak on `threads` threads in GFLOP/s, measured now: the best of `runs` runs of `rounds`
// rounds (2,000,000: about 10 ms), so a neighbour's burst does not lower it.
double FmaPeakGflopsNow(int threads, int runs, int64_t rounds) {
  threads = std::clamp(threads, 1, 7);
  double best = 0;
  for (int rep = 0; rep < runs; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) {
      pool.emplace_back([=] { benchmark::DoNotOptimize(FmaChains(rounds, 2.0f + t)); });
    }
    benchmark::DoNotOptimize(FmaChains(rounds, 2.0f));
    for (auto& th : pool) th.join();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::max(best, threads * kFlopsPerRound * rounds / s * 1e-9);
  }
  return best;
}

// GFLOP per CPU second of each of `threads` threads running the FMA chains at once (the best
// of `runs` runs, the mean over the threads): what one thread gets done per second it runs,
// whatever share of the cores the machine's other load leaves it. Below its 1-thread value
// on 2 threads, the cores slow each other down (shared host core, power, caches).
double FmaPeakGflopsPerCpuSecond(int threads, int runs) {
  threads = std::clamp(threads, 1, 7);
  const int64_t rounds = 2'000'000;
  auto thread_seconds = [] {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
  };
  double best = 0;
  for (int rep = 0; rep < runs; ++rep) {
    std::vector<double> seconds(threads);
    auto run = [&](int t) {
      const double c0 = thread_seconds();
      benchmark::DoNotOptimize(FmaChains(rounds, 2.0f + t));
      seconds[t] = thread_seconds() - c0;
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(run, t);
    run(0);
    for (auto& th : pool) th.join();
    double sum = 0;
    for (double sec : seconds) sum += kFlopsPerRound * rounds / sec * 1e-9;
    best = std::max(best, sum / threads);
  }
  return best;
}

// FmaPeakGflopsNow(threads, 5, 2'000'000), measured once per thread count: the fit benchmarks
// report their GFLOP/s as a share of it.
double FmaPeakGflops(int threads) {
  static std::mutex mutex;
  static std::vector<double> cache(8, 0.0);
  std::lock_guard<std::mutex> lock(mutex);
  threads = std::clamp(threads, 1, 7);
  if (cache[threads] == 0) cache[threads] = FmaPeakGflopsNow(threads, 5, 2'000'000);
  return cache[threads];
}

}  // namespace qscope
