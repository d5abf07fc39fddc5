// What the fronts (web and native VNC) need from the display: admission of a viewer (a socket
// whose other end LibVNCServer serves, or the reason it is turned away), and the counters they
// keep. RemoteDisplay implements the gate.
#pragma once

#include <atomic>
#include <memory>
#include <string>

#include "serve/unique_fd.h"
#include "serve/viewer_relay.h"

namespace qscope::serve {

class ViewerGate {
 public:
  struct Admission {
    UniqueFd vnc;                 // our end of the socket pair (invalid when refused)
    std::string refusal;          // why the viewer is turned away, told through RFB
    std::shared_ptr<void> place;  // the viewer's place, given back when this is released
  };
  virtual ~ViewerGate() = default;
  // Every viewer place is taken.
  virtual bool Full() const = 0;
  // A viewer from `peer` arrived through `via` ("web" or "vnc").
  virtual Admission Admit(const std::string& peer, const char* via) = 0;
};

// Counters of the fronts (cumulative; read by RemoteDisplay::stats()).
struct FrontStats {
  std::atomic<long> http_requests{0};      // complete request heads
  std::atomic<long> refused_host{0};       // Host check failed (403)
  std::atomic<long> refused_token{0};      // no or wrong token (403)
  std::atomic<long> refused_origin{0};     // WebSocket Origin not allowed (403)
  std::atomic<long> refused_full_page{0};  // page load while every viewer place was taken (503)
  std::atomic<long> bad_requests{0};       // malformed heads, bad upgrades, 404/405
  std::atomic<long> header_timeouts{0};    // no complete request head in time (408 / closed)
  std::atomic<long> tls_failures{0};       // failed TLS handshakes
  std::atomic<long> viewers_admitted{0};   // relays started (web and native)
  std::atomic<long> viewers_refused{0};    // turned away through RFB (full, back-off, stopping)
  RelayCounters relay;
};

}  // namespace qscope::serve
