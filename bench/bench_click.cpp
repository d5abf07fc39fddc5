// The server's part of an iteration click, headless: the explorer as `qscope serve` hosts it
// (opening view, 1600x1000, UI type floor), the iteration arrows pressed and released through
// the InputQueue, and the frame that takes the release timed as the render loop runs it
// (Frame + Capture), split as FrameTimings splits it, with what that frame drew: its damage
// area and the vertices of each window's draw lists. This is the first link of the browser
// latency chain (bench_browser.mjs measures the whole chain).
//
//   qscope_bench_click [clicks=30] [width=1600] [height=1000]
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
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

namespace {
// The window a draw list belongs to: its owner's name up to the first "##" or "/".
std::string WindowOf(const ImDrawList* list) {
  std::string name = list->_OwnerName ? list->_OwnerName : "?";
  return name.substr(0, name.find_first_of("#/"));
}
}  // namespace

int main(int argc, char** argv) {
  const int clicks = argc > 1 ? std::atoi(argv[1]) : 30;
  render::FrameDriverOptions fo;
  fo.width = argc > 2 ? std::atoi(argv[2]) : 1600;
  fo.height = argc > 3 ? std::atoi(argv[3]) : 1000;
  fo.min_font_px = render::kUiMinFontPx;
  render::FrameDriver driver(fo);
  explorer::ExplorerOptions eo;
  eo.title_font = driver.title_font();
  explorer::ExplorerApp app(eo);
  auto draw = [&] { app.Draw(); };
  auto settle = [&] {
    for (int i = 0; i < 200 && (driver.WantsFrame() || app.HasBackgroundWork()); ++i) {
      app.WaitIdle(30);
      driver.Frame(draw);
      driver.Capture();
    }
  };
  driver.Settle(draw, 3);
  settle();
  explorer::ExplorerSession& s = app.session();
  std::printf("run %s, %dx%d, iteration %d\n", s.run().dir.c_str(), fo.width, fo.height,
              app.state().iteration);

  std::vector<double> wall, imgui, gl, finish, copy, kpx;
  std::map<std::string, std::vector<double>> vertices;  // per window, of the release frame
  for (int c = 0; c < clicks; ++c) {
    const auto r = s.hit_rects.at(c % 2 == 0 ? "iteration_next" : "iteration_prev");
    const int before = app.state().iteration;
    driver.input().Push(render::InputEvent::MouseMove(r.cx(), r.cy()));
    driver.input().Push(render::InputEvent::MouseButton(0, true));
    driver.Frame(draw);
    driver.Capture();
    settle();
    driver.input().Push(render::InputEvent::MouseButton(0, false));
    const render::FrameTimings t0 = driver.timings();
    const auto start = Clock::now();
    driver.Frame(draw);
    driver.Capture();
    wall.push_back(Ms(Clock::now() - start));
    const render::FrameTimings t1 = driver.timings();
    if (app.state().iteration == before) {
      std::printf("click %d: the iteration did not change\n", c);
      return 1;
    }
    imgui.push_back(t1.imgui_ms - t0.imgui_ms);
    gl.push_back(t1.gl_ms - t0.gl_ms);
    finish.push_back(t1.finish_ms - t0.finish_ms);
    copy.push_back(t1.copy_ms - t0.copy_ms);
    kpx.push_back((t1.pixels_drawn - t0.pixels_drawn) / 1000.0);
    std::map<std::string, double> frame_vertices;
    const ImDrawData* dd = ImGui::GetDrawData();
    for (int i = 0; dd && i < dd->CmdListsCount; ++i)
      frame_vertices[WindowOf(dd->CmdLists[i])] += dd->CmdLists[i]->VtxBuffer.Size;
    for (const auto& [name, n] : frame_vertices) vertices[name].push_back(n);
    settle();
  }
  std::printf(
      "release frame, median of %d clicks: %.1f ms wall (Frame + Capture) = imgui %.1f + gl %.1f "
      "+ raster+finish %.1f + copy+diff %.1f ms; %.0f kpx drawn\n",
      clicks, Median(wall), Median(imgui), Median(gl), Median(finish), Median(copy), Median(kpx));
  double total = 0;
  for (const auto& [name, n] : vertices) total += Median(n);
  std::printf("vertices of that frame: %.0f in all\n", total);
  for (const auto& [name, n] : vertices)
    if (Median(n) >= 0.01 * total) std::printf("  %-28s %8.0f\n", name.c_str(), Median(n));
  return 0;
}
