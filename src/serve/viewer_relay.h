// One viewer's bytes between its connection (a browser's WebSocket or a native VNC viewer's TCP
// stream) and LibVNCServer, which gets the other end of a socket pair. This is what keeps
// untrusted bytes away from LibVNCServer's own WebSocket and TLS code (0.9.14 frees a buffer twice
// on one oversized frame): LibVNCServer peeks at a new connection's first bytes for "GET " or a
// TLS hello *before* it sends its protocol version, so nothing from the viewer is passed on until
// LibVNCServer has spoken, and then only after the viewer's first four bytes were "RFB ".
//   - WebSocket frames are decoded here (websocket.h); only their payload goes on;
//   - an HTTP request or TLS hello on the native port is answered (400) and closed here;
//   - a silent WebSocket viewer is pinged and dropped when nothing comes back; a viewer that
//     stops reading is dropped after write_stall_ms; buffers are bounded both ways.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "serve/byte_stream.h"
#include "serve/unique_fd.h"

namespace qscope::serve {

enum class ViewerFraming { kRaw, kWebSocket };

struct RelayLimits {
  size_t max_websocket_frame = 1 << 20;  // bytes per frame and per message from the viewer
  int ws_ping_interval_ms = 30000;
  int ws_dead_ms = 90000;
  int write_stall_ms = 60000;
};

// Counters summed over every relay of a server.
struct RelayCounters {
  std::atomic<long long> bytes_to_viewers{0};    // RFB bytes (before WebSocket framing)
  std::atomic<long long> bytes_from_viewers{0};  // RFB bytes (after WebSocket decoding)
  std::atomic<long> not_rfb{0};                  // first bytes were not "RFB " (HTTP, TLS, junk)
  std::atomic<long> websocket_errors{0};         // protocol violations (closed with a code)
};

enum class RelayEnd {
  kViewerClosed,   // the viewer hung up or sent a close frame
  kServerClosed,   // LibVNCServer closed its end (password wrong, shutdown, ...)
  kNotRfb,         // the viewer's first bytes were not RFB
  kProtocolError,  // WebSocket violation
  kTimeout,        // dead or stalled viewer
  kStopped,        // the server is stopping
};

struct RelayOutcome {
  RelayEnd end = RelayEnd::kViewerClosed;
  std::string detail;  // e.g. the WebSocket violation, for the log
  uint64_t bytes_to_viewer = 0;
  uint64_t bytes_from_viewer = 0;
};

// Carries one viewer until either side ends. `initial`: bytes already read from the viewer (after
// the HTTP head). `vnc`: this side of the socket pair whose other end LibVNCServer owns.
RelayOutcome RunViewerRelay(ByteStream& viewer, ViewerFraming framing, std::string initial,
                            UniqueFd vnc, const RelayLimits& limits, const std::atomic<bool>& stop,
                            RelayCounters* counters);

// Turns a viewer away the way RFB says: the server's version, then (once the viewer has sent
// its own) no security types and `reason`, which viewers show (noVNC: "Security negotiation
// failed ... (reason: ...)"); over WebSocket then a close frame 1013 with the reason.
void RefuseViewer(ByteStream& viewer, ViewerFraming framing, std::string initial,
                  const std::string& reason, int timeout_ms, const std::atomic<bool>& stop);

// The 400 answer to an HTTP request that reached the native VNC port.
std::string NativePortHttpAnswer();

}  // namespace qscope::serve
