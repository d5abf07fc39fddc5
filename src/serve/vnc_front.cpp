#include "serve/vnc_front.h"

#include "serve/byte_stream.h"
#include "serve/viewer_relay.h"

namespace qscope::serve {

VncFront::VncFront(const std::string& address, int port, const ServeLimits& limits,
                   ViewerGate& gate, EventLog& log, FrontStats& stats)
    : limits_(limits), gate_(gate), log_(log), stats_(stats) {
  // viewers are few; the cap only bounds threads (each relay holds one)
  server_ = std::make_unique<TcpServer>(
      "", address, port, limits.max_http_connections, [this](TcpConnection& c) { Serve(c); },
      [this](int) {
        log_.Note("vnc-full", "VNC port: every connection is busy; one was refused");
      });
}

VncFront::~VncFront() { server_->Shutdown(); }

void VncFront::Serve(TcpConnection& connection) {
  ByteStream stream(connection.fd());
  ViewerGate::Admission admission = gate_.Admit(connection.peer(), "vnc");
  if (!admission.vnc) {
    ++stats_.viewers_refused;
    RefuseViewer(stream, ViewerFraming::kRaw, "", admission.refusal, 5000, connection.stopping());
    return;
  }
  ++stats_.viewers_admitted;
  const RelayLimits relay_limits{limits_.max_websocket_frame, limits_.ws_ping_interval_ms,
                                 limits_.ws_dead_ms, limits_.write_stall_ms};
  const RelayOutcome outcome =
      RunViewerRelay(stream, ViewerFraming::kRaw, "", std::move(admission.vnc), relay_limits,
                     connection.stopping(), &stats_.relay);
  if (outcome.end == RelayEnd::kNotRfb) {
    log_.Note("vnc-not-rfb", "VNC port: closed a connection from " + connection.peer() +
                                 " that did not speak RFB (" +
                                 (outcome.detail.empty() ? "junk" : outcome.detail) + ")");
  }
}

}  // namespace qscope::serve
