// Rendering benchmarks (llvmpipe via OSMesa):
//   BM_PlotFrame        one 1600x1000 frame with a 10,000-point scatter and two 10,000-point
//                       lines in one plot, the mouse dragging (panning) every frame, then the
//                       capture a VNC host would do. Target <= 30 ms.
//   BM_PlotFrameNoCapture  the same without the read-back.
//   BM_SmallChange/partial:1|0  the 10,000-point plot in one window and a button in another; the
//                       mouse goes on and off the button (its highlight is all that changes):
//                       Frame + Capture with partial redraw (only the button's window is drawn,
//                       render/draw_damage.h) against every frame drawn whole.
//   BM_ColdStartShot    the whole `qscope shot` process (start, context, font, shaders, one
//                       1600x1000 gallery PNG, exit). Target <= 1.5 s.
// Run: build-render/qscope_bench_render --benchmark_repetitions=5
// --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <imgui.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>

#include "core/cpu_time.h"
#include "core/rng.h"
#include "plot/plot_context.h"
#include "plot/plot_widget.h"
#include "render/frame_driver.h"
#include "render/gl.h"
#include "render/heatmap_texture.h"

namespace {

using namespace qscope;

double ChildrenCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

plot::PlotSpec BenchSpec() {
  plot::PlotSpec spec;
  spec.title = "10,000-point scatter and two 10,000-point lines";
  spec.x.label = "theta";
  spec.y.label = "Q";
  Rng rng(3);
  plot::Series dots = plot::MakeSeries(plot::SeriesKind::kScatter, "scatter", plot::CycleColor(0));
  plot::Series a = plot::MakeSeries(plot::SeriesKind::kLine, "line a", plot::CycleColor(1));
  plot::Series b = plot::MakeSeries(plot::SeriesKind::kLine, "line b", plot::CycleColor(2));
  for (int i = 0; i < 10000; ++i) {
    const double x = -0.21 + 0.42 * i / 9999.0;
    dots.x.push_back(x);
    dots.y.push_back(50 + 40 * std::sin(60 * x) + 10 * rng.Uniform());
    a.x.push_back(x);
    a.y.push_back(50 + 30 * std::cos(45 * x) + 3 * rng.Uniform());
    b.x.push_back(x);
    b.y.push_back(20 + 200 * x * x + (rng.Uniform() < 0.01 ? 20 : 0));  // with spikes
  }
  spec.series = {dots, a, b};
  return spec;
}

void DrawFull(const plot::PlotSpec& spec, plot::PlotState* state) {
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImGui::GetIO().DisplaySize);
  ImGui::Begin("bench", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoScrollWithMouse);
  plot::DrawPlot("plot", spec, state);
  ImGui::End();
}

void PlotFrame(benchmark::State& bench, bool capture, bool empty = false) {
  render::FrameDriver driver(1600, 1000);
  plot::PlotContext plots(plot::HeatmapTexturesOf<render::HeatmapTexture>());
  const plot::ScopedPlotContext current(&plots);
  plot::PlotSpec spec = BenchSpec();
  if (empty) spec.series.clear();
  plot::PlotState state;
  auto draw = [&] { DrawFull(spec, &state); };
  driver.Settle(draw, 3);
  // press once, then every frame moves the mouse: a pan that changes every pixel of the plot
  driver.input().Push(render::InputEvent::MouseMove(800, 500));
  driver.input().Push(render::InputEvent::MouseButton(0, true));
  driver.Frame(draw);
  int k = 0;
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : bench) {
    driver.input().Push(render::InputEvent::MouseMove(800 + 200 * std::sin(k * 0.1f),
                                                      500 + 100 * std::cos(k * 0.1f)));
    ++k;
    driver.Frame(draw);
    if (capture) {
      benchmark::DoNotOptimize(driver.Capture());
    } else {
      glFinish();  // llvmpipe renders on flush: wait for the pixels, skip the read-back
    }
  }
  bench.counters["process_cpu_ms"] = benchmark::Counter(1e3 * (ProcessCpuSeconds() - cpu0) /
                                                        static_cast<double>(bench.iterations()));
  bench.SetLabel("1600x1000, 3 x 10,000 points");
}

void BM_PlotFrame(benchmark::State& bench) { PlotFrame(bench, true); }
void BM_PlotFrameNoCapture(benchmark::State& bench) { PlotFrame(bench, false); }
// The same frame without series: the fixed cost (clear, window, axes, read-back).
void BM_EmptyPlotFrame(benchmark::State& bench) { PlotFrame(bench, true, true); }

void BM_SmallChange(benchmark::State& bench) {
  render::FrameDriverOptions o;
  o.width = 1600;
  o.height = 1000;
  o.partial_redraw = bench.range(0) != 0;
  render::FrameDriver driver(o);
  plot::PlotContext plots(plot::HeatmapTexturesOf<render::HeatmapTexture>());
  const plot::ScopedPlotContext current(&plots);
  const plot::PlotSpec spec = BenchSpec();
  plot::PlotState state;
  auto draw = [&] {
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(1200, 1000));
    ImGui::Begin("plot", nullptr, ImGuiWindowFlags_NoDecoration);
    plot::DrawPlot("plot", spec, &state);
    ImGui::End();
    ImGui::SetNextWindowPos(ImVec2(1200, 0));
    ImGui::SetNextWindowSize(ImVec2(400, 1000));
    ImGui::Begin("controls", nullptr, ImGuiWindowFlags_NoDecoration);
    ImGui::Button("a button", ImVec2(200, 40));
    ImGui::End();
  };
  driver.Settle(draw, 3);
  int k = 0;
  const double cpu0 = ProcessCpuSeconds();
  const long long pixels0 = driver.timings().pixels_drawn;
  for (auto _ : bench) {
    // on the button, then beside it (inside the same window)
    driver.input().Push(render::InputEvent::MouseMove(1300.0f, k % 2 ? 30.0f : 500.0f));
    ++k;
    driver.Frame(draw);
    benchmark::DoNotOptimize(driver.Capture());
  }
  bench.counters["process_cpu_ms"] = benchmark::Counter(1e3 * (ProcessCpuSeconds() - cpu0) /
                                                        static_cast<double>(bench.iterations()));
  bench.counters["kpx_drawn"] =
      benchmark::Counter(static_cast<double>(driver.timings().pixels_drawn - pixels0) / 1e3 /
                         static_cast<double>(bench.iterations()));
  bench.SetLabel(o.partial_redraw ? "partial redraw" : "every frame whole");
}

// The cold start of a whole `qscope shot` process rendering one 1600x1000 gallery PNG.
void BM_ColdStartShot(benchmark::State& bench) {
  char dir_tmpl[] = "/tmp/qscope_bench_render_XXXXXX";
  const std::string dir = mkdtemp(dir_tmpl);
  const std::string scene = dir + "/scene.json";
  std::ofstream(scene)
      << R"({"size": [1600, 1000], "panels": [{"type": "gallery", "rect": [0, 0, 1, 1],
      "state": {"plot": "all", "points": 10000}}]})";
  const std::string cmd =
      std::string(QSCOPE_BINARY) + " shot --scene " + scene + " --out " + dir + " > /dev/null";
  const double cpu0 = ChildrenCpuSeconds();
  for (auto _ : bench) {
    if (std::system(cmd.c_str()) != 0) {
      bench.SkipWithError("qscope shot failed");
      break;
    }
  }
  bench.counters["process_cpu_ms"] = benchmark::Counter(1e3 * (ChildrenCpuSeconds() - cpu0) /
                                                        static_cast<double>(bench.iterations()));
  std::remove((dir + "/scene.png").c_str());
  std::remove(scene.c_str());
  rmdir(dir.c_str());
}

}  // namespace

BENCHMARK(BM_PlotFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_PlotFrameNoCapture)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_EmptyPlotFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_SmallChange)
    ->Arg(1)
    ->Arg(0)
    ->ArgName("partial")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);
BENCHMARK(BM_ColdStartShot)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK_MAIN();
