// Remote display benchmark: latency from a VNC pointer event to the framebuffer update that shows
// its effect, on loopback, at 1600x1000, and bytes a connected viewer receives while idle, for
// each way in: the native VNC port, the WebSocket front (ws) and the WebSocket front over TLS
// (wss), in the same run so that they can be compared.
//
//   build/qscope_bench_serve [--samples 60] [--idle-seconds 10] [--size 1600x1000]
//                            [--encodings "tight zrle raw"] [--paths native,ws,wss]
//
// Method: the demo scene (src/serve/demo_ui.h) is served in-process on free loopback ports;
// a libvncclient viewer clicks the slider alternately at 20% and 80%, so the bar pixel at 50%
// flips between grey and blue. Latency = time from sending the press to the first framebuffer
// update after which that pixel shows the new colour (render + capture + diff + encode + relay +
// send + decode), with 400 ms between clicks so that the settling frames of one click do not
// queue ahead of the next. libvncclient does not speak WebSocket: for ws and wss it connects to
// a bridge in this process (tests/serve/ws_test_client.h) that frames and unframes, so those
// paths include one more loopback hop than a browser would have. Idle: the viewer stays connected
// and pumps messages; bytes = TCP_INFO bytes received over the idle window, scaled to one minute.
#include <sys/stat.h>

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
#include "support/temp_dir.h"
#include "vnc_test_client.h"
#include "ws_test_client.h"

using namespace qscope::serve;
using Clock = std::chrono::steady_clock;

namespace {

struct PathResult {
  std::string name;
  std::vector<double> ms;  // sorted latencies
  double frame_ms = 0, capture_ms = 0;
  long frames = 0;
  long long idle_bytes = 0;
  long idle_updates = 0, idle_frames = 0;
  double Pct(double p) const {
    return ms.empty() ? 0.0
                      : ms[std::min(ms.size() - 1, static_cast<size_t>(p * (ms.size() - 1) + 0.5))];
  }
};

// Clicks through a viewer connected to `port` and measures; false when it cannot connect.
bool Measure(RemoteDisplay& display, int port, const std::string& encodings, int width, int height,
             int samples, double idle_seconds, PathResult* result) {
  testing::VncTestClient client(encodings);
  if (!client.Connect(port)) return false;
  client.PumpUntil([&] { return client.updates_received() > 0; }, 20000);
  client.Pump(500);
  // the bar pixel at 50% of its length; blue when value > 0.5
  const int probe_x = static_cast<int>(width * (0.10 + 0.80 * 0.5));
  const int probe_y = height * 7 / 10;
  auto is_blue = [&] {
    const uint32_t c = client.Rgb(probe_x, probe_y);
    return ((c >> 16) & 255) < 120 && (c & 255) > 150;
  };
  const RemoteDisplayStats before = display.stats();
  for (int i = 0; i < samples; ++i) {
    const bool want_blue = !is_blue();
    const int x = static_cast<int>(width * (0.10 + 0.80 * (want_blue ? 0.8 : 0.2)));
    const int y = height / 2;
    const auto t0 = Clock::now();
    client.Pointer(x, y, 1);
    client.Pointer(x, y, 0);
    if (!client.PumpUntil([&] { return is_blue() == want_blue; }, 5000)) {
      std::fprintf(stderr, "bench_serve: %s sample %d: no update within 5 s\n",
                   result->name.c_str(), i);
      continue;
    }
    result->ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    client.Pump(400);  // the settling frames after each click finish: isolated clicks
  }
  const RemoteDisplayStats after = display.stats();
  result->frames = after.frames_rendered - before.frames_rendered;
  if (result->frames > 0) {
    result->frame_ms = (after.render_ms - before.render_ms) / result->frames;
    result->capture_ms = (after.capture_ms - before.capture_ms) / result->frames;
  }
  std::sort(result->ms.begin(), result->ms.end());
  // idle: nothing touches the input
  client.Pump(1000);
  const long long bytes0 = client.BytesReceived();
  const long frames0 = display.stats().frames_rendered;
  const long updates0 = client.updates_received();
  client.Pump(static_cast<int>(idle_seconds * 1000));
  result->idle_bytes = client.BytesReceived() - bytes0;
  result->idle_frames = display.stats().frames_rendered - frames0;
  result->idle_updates = client.updates_received() - updates0;
  return true;
}

// One display (one at a time: ImGui's context is global) serving the demo, measured through
// `paths` (native: the VNC port; ws / wss: the web front through a bridge).
void MeasureDisplay(const ServeOptions& options, const std::vector<std::string>& paths,
                    const std::string& encodings, int samples, double idle_seconds,
                    std::vector<PathResult>* results) {
  DemoState state;
  RemoteDisplay display(options, MakeDemoApp(state));
  std::thread render([&] { display.Run(); });
  while (!display.Ready()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  for (const std::string& path : paths) {
    PathResult r;
    r.name = path;
    bool ok;
    if (path == "native") {
      ok = Measure(display, display.vnc_port(), encodings, options.width, options.height, samples,
                   idle_seconds, &r);
    } else {
      const bool tls = path == "wss";
      const std::string origin = std::string(tls ? "https" : "http") +
                                 "://127.0.0.1:" + std::to_string(display.web_port());
      testing::WsBridge bridge(display.web_port(), "/websockify?token=" + display.token(), origin,
                               tls);
      ok = Measure(display, bridge.port(), encodings, options.width, options.height, samples,
                   idle_seconds, &r);
    }
    if (ok) {
      results->push_back(std::move(r));
    } else {
      std::fprintf(stderr, "bench_serve: %s: cannot connect\n", path.c_str());
    }
  }
  display.Stop();
  render.join();
}

}  // namespace

int main(int argc, char** argv) {
  int samples = 60;
  double idle_seconds = 10;
  int width = 1600, height = 1000;
  std::string encodings = "tight zrle raw";
  std::string path_list = "native,ws,wss";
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
    else if (a == "--paths")
      path_list = argv[i + 1];
    else {
      std::fprintf(stderr, "bench_serve: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  std::vector<std::string> plain_paths;
  bool want_wss = false;
  for (size_t at = 0; at <= path_list.size();) {
    const size_t comma = std::min(path_list.find(',', at), path_list.size());
    const std::string p = path_list.substr(at, comma - at);
    if (p == "wss") {
      want_wss = true;
    } else if (p == "native" || p == "ws") {
      plain_paths.push_back(p);
    } else {
      std::fprintf(stderr, "bench_serve: --paths: unknown path '%s' (native, ws, wss)\n",
                   p.c_str());
      return 2;
    }
    at = comma + 1;
  }

  ServeOptions options;
  options.vnc_port = 0;
  options.web_port = 0;
  options.width = width;
  options.height = height;
  std::vector<PathResult> results;
  if (!plain_paths.empty())
    MeasureDisplay(options, plain_paths, encodings, samples, idle_seconds, &results);
  if (want_wss) {
    qscope::test::TempDir dir;
    const std::string cert = dir.File("cert.pem"), key = dir.File("key.pem");
    const std::string cmd =
        "openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj /CN=127.0.0.1 -keyout '" + key +
        "' -out '" + cert + "' >/dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) {
      std::fprintf(stderr, "bench_serve: openssl missing: wss not measured\n");
    } else {
      chmod(key.c_str(), 0600);
      ServeOptions tls = options;
      tls.vnc_port = -1;
      tls.tls_cert = cert;
      tls.tls_key = key;
      MeasureDisplay(tls, {"wss"}, encodings, samples, idle_seconds, &results);
    }
  }

  std::printf("bench_serve: %dx%d, encodings \"%s\", %d samples per path\n", width, height,
              encodings.c_str(), samples);
  double native_median = 0;
  for (const PathResult& r : results) {
    if (r.name == "native") native_median = r.Pct(0.5);
  }
  for (const PathResult& r : results) {
    char ratio[64] = "";
    if (native_median > 0 && r.name != "native")
      std::snprintf(ratio, sizeof ratio, " = %.2fx native", r.Pct(0.5) / native_median);
    std::printf("%-6s pointer->update: median %.1f ms%s, p95 %.1f ms, min %.1f, max %.1f (%zu)\n",
                r.name.c_str(), r.Pct(0.5), ratio, r.Pct(0.95), r.ms.empty() ? 0 : r.ms.front(),
                r.ms.empty() ? 0 : r.ms.back(), r.ms.size());
    std::printf("       server per frame: render %.1f ms, capture+diff+copy %.1f ms (%ld frames)\n",
                r.frame_ms, r.capture_ms, r.frames);
    std::printf("       idle: %lld bytes, %ld updates, %ld frames in %.0f s -> %.0f bytes/minute\n",
                r.idle_bytes, r.idle_updates, r.idle_frames, idle_seconds,
                r.idle_bytes * 60.0 / idle_seconds);
  }
  return results.empty() ? 1 : 0;
}
