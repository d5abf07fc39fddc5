// The listening TCP socket both servers (RFB/WebSocket and the noVNC file server) open.
#pragma once

#include <string>

namespace qscope::serve {

// Resolves `address` ("localhost" means 127.0.0.1), binds `port` (0 = any free port) with
// SO_REUSEADDR and listens with `backlog`. Returns the socket; throws std::runtime_error
// "<what> on ADDRESS:PORT: reason" (or "cannot resolve ADDRESS") prefixed with `label`.
int ListenTcp(const std::string& address, int port, int backlog, const std::string& label,
              const std::string& what);

}  // namespace qscope::serve
