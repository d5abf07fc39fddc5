// The demo served in-process for the serve tests: a RemoteDisplay on free loopback ports
// rendering on its own thread, and helpers to compare a viewer's picture with the served one.
// One server at a time (ImGui's context is global).
#pragma once

#include <sys/stat.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "serve/demo_ui.h"
#include "serve/remote_display.h"
#include "support/temp_dir.h"
#include "vnc_test_client.h"

namespace qscope::serve::testing {

constexpr int kW = 640, kH = 400;  // small: llvmpipe frames are cheap on a busy 2-core machine

// The demo served on a free port, rendering on its own thread.
struct TestServer {
  DemoState state;
  std::unique_ptr<RemoteDisplay> display;
  std::thread thread;
  std::atomic<bool> failed{false};

  // The native VNC port is always on (port 0); the web front only when options.web_port == 0.
  explicit TestServer(ServeOptions options = {}) {
    options.vnc_port = 0;
    if (options.web_port != 0) options.web_port = -1;
    options.width = kW;
    options.height = kH;
    options.verbose =
        std::getenv("QSCOPE_SERVE_VERBOSE") != nullptr;  // LibVNCServer's log on stderr
    display = std::make_unique<RemoteDisplay>(options, MakeDemoApp(state));
    thread = std::thread([this] {
      try {
        display->Run();
      } catch (...) {
        failed = true;
      }
    });
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!display->Ready() && !failed && std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  ~TestServer() {
    display->Stop();
    thread.join();
  }
  int port() const { return display->vnc_port(); }
  int web_port() const { return display->web_port(); }
};

// The client's picture equals the server's served framebuffer (RGB, exact: lossless encodings).
inline std::string g_mismatch;  // the first difference SameAsServer saw, for failure messages
inline bool SameAsServer(const VncTestClient& c, const RemoteDisplay& d) {
  const render::RgbaImage img = d.Snapshot();
  if (img.width != c.width() || img.height != c.height()) {
    g_mismatch = "size " + std::to_string(c.width()) + "x" + std::to_string(c.height()) +
                 " vs server " + std::to_string(img.width) + "x" + std::to_string(img.height);
    return false;
  }
  const std::vector<uint8_t> px = c.Pixels();
  for (size_t i = 0; i < px.size(); i += 4) {
    if (px[i] != img.pixels[i] || px[i + 1] != img.pixels[i + 1] ||
        px[i + 2] != img.pixels[i + 2]) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "pixel %zu: client %d,%d,%d server %d,%d,%d", i / 4, px[i],
                    px[i + 1], px[i + 2], img.pixels[i], img.pixels[i + 1], img.pixels[i + 2]);
      g_mismatch = buf;
      return false;
    }
  }
  return true;
}

// Pumps `c` until its picture equals the served one; reports the last difference on failure.
#define REQUIRE_SAME_AS_SERVER(c, server)                                                   \
  do {                                                                                      \
    const bool same_ = (c).PumpUntil(                                                       \
        [&] { return (c).updates_received() > 0 && SameAsServer((c), *(server).display); }, \
        10000);                                                                             \
    INFO(g_mismatch);                                                                       \
    REQUIRE(same_);                                                                         \
  } while (0)

inline bool WaitUntil(const std::function<bool()>& pred, int timeout_ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (!pred()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// demo layout (demo_ui.h)
inline int ButtonX(int w) { return w / 4; }
inline int ButtonY(int h) { return h * 3 / 10; }
inline int SliderX(int w, double value) { return static_cast<int>(w * (0.10 + 0.80 * value)); }
inline int SliderY(int h) { return h / 2; }
inline uint32_t BarPixel(const VncTestClient& c, double fraction) {
  return c.Rgb(static_cast<int>(c.width() * (0.10 + 0.80 * fraction)), c.height() * 7 / 10);
}
constexpr uint32_t kBarBlue = 40 << 16 | 110 << 8 | 200;
constexpr uint32_t kBarGrey = 220 << 16 | 220 << 8 | 220;

inline std::string WritePassword(const test::TempDir& dir, const std::string& name,
                                 const std::string& pw) {
  const std::string path = dir.File(name);
  std::ofstream(path) << pw << "\n";
  chmod(path.c_str(), 0600);
  return path;
}

}  // namespace qscope::serve::testing
