// The native RFB port (`--vnc-port`, off by default) for VNC viewers (TigerVNC, Remmina, ...).
// Every connection is relayed like a browser's (viewer_relay.h): an HTTP request (a WebSocket
// upgrade, a browser pointed at the wrong port) or a TLS hello is answered and closed here, so
// LibVNCServer's own WebSocket and TLS code never sees a byte.
#pragma once

#include <memory>
#include <string>

#include "serve/event_log.h"
#include "serve/serve_options.h"
#include "serve/tcp_server.h"
#include "serve/viewer_gate.h"

namespace qscope::serve {

class VncFront {
 public:
  // Binds `address`:`port`. Throws std::runtime_error when it cannot.
  VncFront(const std::string& address, int port, const ServeLimits& limits, ViewerGate& gate,
           EventLog& log, FrontStats& stats);
  ~VncFront();
  void Start() { server_->Start(); }
  void Shutdown() { server_->Shutdown(); }
  int port() const { return server_->port(); }

 private:
  void Serve(TcpConnection& connection);

  ServeLimits limits_;
  ViewerGate& gate_;
  EventLog& log_;
  FrontStats& stats_;
  std::unique_ptr<TcpServer> server_;
};

}  // namespace qscope::serve
