// The explorer's responsiveness, driven headlessly through the InputQueue: after a slider
// change (a drag of the theta_dot slider), the time until the coarse slice is on screen and
// until the full 10,000-point slice is, and the UI frame times while computing. Greedy net
// policy of the bundled run, both first actions, K = 1000. Frames are paced at 30 Hz as a
// host would (qscope serve renders on demand); each trial moves the slider to a new value so
// nothing comes from the cache. Prints medians (and max frame time).
//
//   qscope_bench_explorer [trials=7] [threads=0]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "bench_timing.h"
#include "explorer/explorer_session.h"
#include "explorer/explorer_state.h"
#include "explorer/panels/explorer_app.h"
#include "render/frame_driver.h"

using namespace qscope;
using bench::Clock;
using bench::Median;
using bench::Ms;

int main(int argc, char** argv) {
  const int trials = argc > 1 ? std::atoi(argv[1]) : 7;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 0;
  render::FrameDriver driver(1600, 1000);
  explorer::ExplorerApp app({.run_dir = "default", .num_threads = threads});
  explorer::ExplorerState& st = app.state();
  st.policy.kind = explorer::PolicyKind::kGreedy;
  st.horizon = 1000;
  st.slice.points = 10000;
  st.magnifiers.clear();  // the slice alone
  st.slice_plot.magnifier = false;
  st.map_enabled = false;
  st.player_index = -1;
  auto draw = [&] { app.Draw(); };
  for (int i = 0; i < 3; ++i) driver.Frame(draw);
  app.WaitIdle(60);
  for (int i = 0; i < 3; ++i) driver.Frame(draw);
  explorer::ExplorerSession& s = app.session();
  std::printf("run %s, iteration %d, %d points, K = %d, rollout threads %d\n", s.run().dir.c_str(),
              st.iteration, st.slice.points, st.horizon, threads);

  std::vector<double> coarse_ms, full_ms, frame_ms;
  double worst_frame = 0;
  const auto period = std::chrono::milliseconds(33);
  for (int t = 0; t < trials; ++t) {
    const auto r = s.hit_rects.at("fixed_theta_dot");
    // a new value each trial: from the track's centre to a different point
    const float x1 = r.x0 + (0.15f + 0.1f * t) * (r.x1 - r.x0);
    driver.input().PushDrag(r.cx(), r.cy(), x1, r.cy(), 0, 3);
    // frames until the release is applied (the drag's value changes on the way too)
    std::string key_before = s.slice().key;
    while (!driver.input().Empty()) driver.Frame(draw);
    const std::string key = s.slice().key;
    if (key == key_before) {
      std::printf("trial %d: slider did not change the slice\n", t);
      continue;
    }
    const auto t0 = Clock::now();
    double coarse = -1, full = -1;
    auto next = t0;
    while (full < 0 && Ms(Clock::now() - t0) < 20000) {
      const auto f0 = Clock::now();
      driver.Frame(draw);
      const double fm = Ms(Clock::now() - f0);
      const explorer::SliceView& v = s.slice();
      const bool shown = v.key == key && !v.stale && !v.curves.xs.empty();
      if (shown && coarse < 0) coarse = Ms(Clock::now() - t0);
      if (shown && v.curves.xs.size() == static_cast<size_t>(st.slice.points))
        full = Ms(Clock::now() - t0);
      frame_ms.push_back(fm);
      worst_frame = std::max(worst_frame, fm);
      next += period;
      std::this_thread::sleep_until(next);
    }
    coarse_ms.push_back(coarse);
    full_ms.push_back(full);
    std::printf("trial %d: theta_dot = %+.3f  coarse on screen %.0f ms  full on screen %.0f ms\n",
                t, st.slice.fixed.theta_dot, coarse, full);
  }
  std::printf(
      "median: coarse slice on screen %.0f ms (target <= 100), full 10,000-point slice %.0f ms "
      "(target <= "
      "1000), UI frame while computing %.1f ms (max %.1f, target < 33), %zu frames\n",
      Median(coarse_ms), Median(full_ms), Median(frame_ms), worst_frame, frame_ms.size());
  return 0;
}
