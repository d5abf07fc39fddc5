// Options of the remote display (`qscope serve`) and their validation: addresses, ports, sizes,
// secrets (passwords, token), TLS files, limits. Everything that can be rejected is rejected
// here, before any socket opens.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "serve/http_request.h"

namespace qscope::serve {

// A bad option; the message names the flag and the value ("--size 0x5: ...").
class ServeOptionError : public std::runtime_error {
 public:
  ServeOptionError(const std::string& flag, const std::string& value, const std::string& why)
      : std::runtime_error(flag + " " + value + ": " + why),
        flag_(flag),
        value_(value),
        why_(why) {}
  const std::string& flag() const { return flag_; }
  const std::string& value() const { return value_; }
  const std::string& why() const { return why_; }

 private:
  std::string flag_, value_, why_;
};

// Timeouts and caps of the fronts (no flags: tests shrink them).
struct ServeLimits {
  int header_timeout_ms = 10000;  // a request head must be complete within this (slowloris)
  int idle_timeout_ms = 15000;    // a kept-alive connection without a new request is closed
  int max_http_connections = 64;  // at once; beyond, the one waiting longest for a request
                                  // head is dropped for the newcomer
  int max_requests_per_connection = 200;
  int rfb_handshake_timeout_ms = 30000;  // a viewer must be through RFB's handshake (password)
  int ws_ping_interval_ms = 30000;       // a silent WebSocket viewer is pinged after this
  int ws_dead_ms = 90000;                // ... and dropped when nothing came back for this long
  int write_stall_ms = 60000;            // a viewer that reads nothing for this long is dropped
  int login_backoff_ms = 1000;           // wait after a failed VNC login; doubles per failure
  int login_backoff_max_ms = 300000;     // ... up to this
  size_t max_websocket_frame = 1 << 20;  // bytes in one WebSocket frame / message from a viewer
  HttpLimits http;
};

struct ServeOptions {
  std::string listen = "127.0.0.1";  // numeric IPv4/IPv6 address or "localhost"
  int web_port = 6080;  // the page and browsers' sessions (HTTP + WebSocket); 0 = any, -1 = none
  int vnc_port = -1;    // native RFB for VNC viewers; -1 = none, 0 = any free port
  std::string password_file;               // full-control VNC password (first line of the file)
  std::string view_only_password_file;     // view-only VNC password (first line)
  std::string token_file;                  // the session token (first line); "" = random per start
  bool no_token = false;                   // no token at all (only with insecure)
  std::vector<std::string> allow_origins;  // more origins whose pages may open the session
  std::vector<std::string> allow_hosts;    // more Host names the web front answers to
  std::string tls_cert;                    // PEM certificate (chain) for https/wss
  std::string tls_key;                     // PEM private key of tls_cert
  int width = 1600;                        // initial framebuffer size in pixels
  int height = 1000;
  bool insecure = false;  // allow unprotected set-ups (non-loopback without TLS/password, no token)
  std::string web_root;   // noVNC directory; empty = /usr/share/novnc
  double max_fps = 60;    // frame rate cap while busy or settling (input is never delayed)
  int max_viewers = 8;    // viewers at once, web and native together; more are refused
  bool verbose = false;   // LibVNCServer's own log on stderr
  ServeLimits limits;
};

// Secrets read from the option files or made at start (empty when not used).
struct ServeSecrets {
  std::string full;       // VNC password, full control
  std::string view_only;  // VNC password, view only
  std::string token;      // web session token
};

// True for 127.0.0.0/8, ::1 and "localhost".
bool IsLoopbackAddress(const std::string& address);

// Parses "WxH" (each 64..8192). Throws ServeOptionError naming `flag`.
void ParseSize(const std::string& flag, const std::string& text, int* width, int* height);

// The first line (without \r\n) of a regular file of at most `max_bytes`; `what` names it in
// errors ("password file"). Throws ServeOptionError for a missing, non-regular (FIFO, device,
// directory), oversized or unreadable file, or an empty first line.
std::string ReadFirstLineOfSmallFile(const std::string& flag, const std::string& path,
                                     size_t max_bytes, const std::string& what);
// The whole of a regular file of at most `max_bytes` (same errors, emptiness allowed).
std::string ReadSmallFile(const std::string& flag, const std::string& path, size_t max_bytes,
                          const std::string& what);

// Reads the first line of a password file. Throws ServeOptionError.
std::string ReadPasswordFile(const std::string& flag, const std::string& path);

// Checks ports, size, address, TLS files, origins and the safety rules, reads the secrets (and
// makes the token), and returns them plus warnings to print (one line each, e.g. the --insecure
// warning, or that VNC authentication uses only the first 8 characters).
ServeSecrets ValidateServeOptions(const ServeOptions& options, std::string* warnings);

}  // namespace qscope::serve
