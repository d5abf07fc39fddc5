// Remote display benchmark: latency from a VNC pointer event to the framebuffer update that shows
// its effect, on loopback, at 1600x1000; and bytes a connected viewer receives while idle.
//
//   build/qscope_bench_serve [--samples 60] [--idle-seconds 20] [--size 1600x1000] [--encodings
//   "tight zrle raw"]
//
// Method: the demo scene (src/serve/demo_ui.h) is served in-process on a free loopback port;
// a libvncclient viewer clicks the slider alternately at 20% and 80%, so the bar pixel at 50%
// flips between grey and blue. Latency = time from sending the press to the first framebuffer
// update after which that pixel shows the new colour (render + capture + diff + encode + send +
// decode), with 400 ms between clicks so that the settling frames of one click do not queue
// ahead of the next. Idle: the viewer stays connected and pumps messages; bytes = TCP_INFO bytes
// received over the idle window, scaled to one minute; frames rendered over the window are reported
// too.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "serve/demo_ui.h"
#include "serve/remote_display.h"
#include "vnc_test_client.h"

using namespace qscope::serve;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  int samples = 60;
  double idle_seconds = 20;
  int width = 1600, height = 1000;
  std::string encodings = "tight zrle raw";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--samples")
      samples = std::max(5, std::atoi(argv[i + 1]));
    else if (a == "--idle-seconds")
      idle_seconds = std::max(1.0, std::atof(argv[i + 1]));
    else if (a == "--size")
      ParseSize("--size", argv[i + 1], &width, &height);
    else if (a == "--encodings")
      encodings = argv[i + 1];
    else {
      std::fprintf(stderr, "bench_serve: unknown option %s\n", a.c_str());
      return 2;
    }
  }

  DemoState state;
  ServeOptions options;
  options.vnc_port = 0;
  options.web_port = -1;
  options.width = width;
  options.height = height;
  RemoteDisplay display(options, MakeDemoApp(state));
  std::thread render([&] { display.Run(); });
  while (!display.Ready()) std::this_thread::sleep_for(std::chrono::milliseconds(10));

  testing::VncTestClient client(encodings);
  if (!client.Connect(display.vnc_port())) {
    std::fprintf(stderr, "bench_serve: cannot connect\n");
    display.Stop();
    render.join();
    return 1;
  }
  client.PumpUntil([&] { return client.updates_received() > 0; }, 20000);
  client.Pump(500);

  // the bar pixel at 50% of its length; blue when value > 0.5
  const int probe_x = static_cast<int>(width * (0.10 + 0.80 * 0.5));
  const int probe_y = height * 7 / 10;
  auto is_blue = [&] {
    const uint32_t c = client.Rgb(probe_x, probe_y);
    return ((c >> 16) & 255) < 120 && (c & 255) > 150;
  };
  std::vector<double> ms;
  const RemoteDisplayStats before = display.stats();
  const long frames_before = before.frames_rendered;
  for (int i = 0; i < samples; ++i) {
    const bool want_blue = !is_blue();
    const int x = static_cast<int>(width * (0.10 + 0.80 * (want_blue ? 0.8 : 0.2)));
    const int y = height / 2;
    const auto t0 = Clock::now();
    client.Pointer(x, y, 1);
    client.Pointer(x, y, 0);
    if (!client.PumpUntil([&] { return is_blue() == want_blue; }, 5000)) {
      std::fprintf(stderr, "bench_serve: sample %d: no update within 5 s\n", i);
      continue;
    }
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    client.Pump(
        400);  // let the settling frames after each click finish (3 x ~frame time): isolated clicks
  }
  const RemoteDisplayStats after = display.stats();
  const long frames_latency = after.frames_rendered - frames_before;
  const double frame_ms =
      frames_latency > 0 ? (after.render_ms - before.render_ms) / frames_latency : 0;
  const double capture_ms =
      frames_latency > 0 ? (after.capture_ms - before.capture_ms) / frames_latency : 0;
  std::sort(ms.begin(), ms.end());
  auto pct = [&](double p) {
    return ms.empty() ? 0.0
                      : ms[std::min(ms.size() - 1, static_cast<size_t>(p * (ms.size() - 1) + 0.5))];
  };

  // idle: nothing touches the input
  client.Pump(1000);
  const long long bytes0 = client.BytesReceived();
  const long frames0 = display.stats().frames_rendered;
  const long updates0 = client.updates_received();
  client.Pump(static_cast<int>(idle_seconds * 1000));
  const long long idle_bytes = client.BytesReceived() - bytes0;
  const long idle_frames = display.stats().frames_rendered - frames0;
  const long idle_updates = client.updates_received() - updates0;

  std::printf(
      "bench_serve: %dx%d, encodings \"%s\", %zu/%d samples, %ld frames rendered while sampling\n",
      width, height, encodings.c_str(), ms.size(), samples, frames_latency);
  std::printf(
      "pointer->update latency: median %.1f ms, p95 %.1f ms, min %.1f ms, max %.1f ms (targets: "
      "median <= 50, p95 <= 120)\n",
      pct(0.5), pct(0.95), ms.empty() ? 0 : ms.front(), ms.empty() ? 0 : ms.back());
  std::printf(
      "server side per frame: render %.1f ms, capture+diff+copy %.1f ms (rest: queueing, encode, "
      "loopback, decode)\n",
      frame_ms, capture_ms);
  std::printf(
      "idle: %lld bytes, %ld updates, %ld frames rendered in %.0f s -> %.0f bytes per idle "
      "minute\n",
      idle_bytes, idle_updates, idle_frames, idle_seconds, idle_bytes * 60.0 / idle_seconds);
  client.Close();
  display.Stop();
  render.join();
  const bool ok = !ms.empty() && pct(0.5) <= 50 && pct(0.95) <= 120;
  std::printf("%s\n", ok ? "targets met" : "targets NOT met");
  return 0;
}
