// The remote display: renders a ServeApp off-screen (FrameDriver) and serves it over VNC
// (LibVNCServer, threaded; noVNC connects to the same port over WebSocket), plus the noVNC files
// over HTTP. One shared session: every viewer sees the same picture; view-only viewers' input and
// resize requests are dropped.
//
//   RemoteDisplay display(options, app);   // validates, binds the ports (throws on failure)
//   std::puts(display.Url().c_str());
//   display.Run();                          // render loop on this thread until Stop()
//
// Threads: LibVNCServer runs one input and one output thread per client; its input callbacks only
// push events into the FrameDriver's InputQueue and wake the render thread. The render thread
// (the one calling Run) owns the GL context, draws only when input, a resize, owed settling frames
// or the app's background work ask for it, and marks only the changed rectangle as modified, so an
// idle session sends nothing.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "render/image.h"
#include "serve/serve_app.h"
#include "serve/serve_options.h"

namespace qscope::serve {

// Counters for tests and the benchmark (all cumulative since start).
struct RemoteDisplayStats {
  long frames_rendered = 0;          // ImGui frames run
  long updates_marked = 0;           // captures that changed pixels (rectangles marked modified)
  long clients_accepted = 0;         // connections handed to LibVNCServer
  int clients_connected = 0;         // clients alive now
  long input_events = 0;             // events pushed into the input queue
  long input_dropped_view_only = 0;  // pointer/key/resize events dropped from view-only clients
  long resizes = 0;                  // framebuffer size changes
  double render_ms = 0;              // total time in FrameDriver::Frame (ImGui + llvmpipe)
  double capture_ms = 0;             // total time in Capture + copying the changed rectangle
  int width = 0, height = 0;         // current framebuffer size
};

class RemoteDisplay {
 public:
  // Validates `options` (throws ServeOptionError), reads the passwords, binds the RFB port and,
  // unless web_port == -1, the HTTP port. Throws std::runtime_error when a port cannot be bound.
  RemoteDisplay(const ServeOptions& options, ServeApp app);
  ~RemoteDisplay();  // disconnects every client and waits (bounded) for their threads
  RemoteDisplay(const RemoteDisplay&) = delete;
  RemoteDisplay& operator=(const RemoteDisplay&) = delete;

  // Renders and serves until Stop() (from any thread or a signal handler's helper thread).
  // Creates the FrameDriver on the calling thread; throws render::RenderError on GL failure.
  void Run();
  // Thread-safe; Run() returns soon after.
  void Stop();
  // True once Run() has rendered and published the first frame.
  bool Ready() const { return ready_.load(); }

  int port() const { return port_; }
  int web_port() const;            // -1 without the web server
  std::string Url() const;         // the noVNC URL that opens a working session
  std::string VncAddress() const;  // host:port for plain VNC clients
  const std::string& warnings() const { return warnings_; }  // lines to print at start

  RemoteDisplayStats stats() const;
  // A copy of the framebuffer as served (RGBA, top-down). Thread-safe.
  render::RgbaImage Snapshot() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string warnings_;
  int port_ = 0;
  std::atomic<bool> ready_{false};
};

}  // namespace qscope::serve
