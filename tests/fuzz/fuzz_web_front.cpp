// libFuzzer harness of the web front's parsing: one input is one connection as the front would
// read it. Byte 0 chooses the set-up (TLS or not, every viewer place taken, the piece size the
// bytes arrive in); the rest is the request head and, after it, the WebSocket frames.
//
// Checked on every input, beyond "no crash, no sanitizer report":
//   - the parser reaches the same answer fed whole as fed byte by byte (incremental = one-shot),
//     and a complete head ends exactly at its blank line;
//   - the decision never hands out the token, never routes a path with "..", and only upgrades
//     requests that carry a valid key, pass the Host check and (if any) the Origin check;
//   - the WebSocket decoder gives the same data, events and close code in any piece size, never
//     more data than bytes in, and takes nothing after a failure or a close frame.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "serve/http_request.h"
#include "serve/web_policy.h"
#include "serve/websocket.h"

namespace {

using namespace qscope::serve;

// Aborts (a finding for libFuzzer) naming the invariant that broke.
#define Require(ok)                                                                            \
  do {                                                                                         \
    if (!(ok)) {                                                                               \
      std::fprintf(stderr, "fuzz_web_front: invariant broken: %s (line %d)\n", #ok, __LINE__); \
      std::abort();                                                                            \
    }                                                                                          \
  } while (0)

struct Decoded {
  bool ok = true;
  std::string data;
  std::vector<WebSocketDecoder::Event> events;
  uint16_t code = 0;
  bool closed = false;
};

Decoded Decode(std::string_view bytes, size_t piece) {
  WebSocketDecoder d(WebSocketLimits{4096, 8192});  // small caps: reachable by the fuzzer
  Decoded r;
  for (size_t i = 0; i < bytes.size(); i += piece) {
    const size_t n = std::min(piece, bytes.size() - i);
    const bool ok =
        d.Feed(reinterpret_cast<const uint8_t*>(bytes.data() + i), n, &r.data, &r.events);
    if (!r.ok) Require(!ok);  // once failed, always failed
    r.ok = r.ok && ok;
  }
  r.code = d.close_code();
  r.closed = d.closed();
  return r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t setup = data[0];
  const std::string_view input(reinterpret_cast<const char*>(data + 1), size - 1);
  static const size_t kPieces[8] = {1, 2, 3, 7, 16, 100, 4096, 1 << 20};
  const size_t piece = kPieces[(setup >> 2) & 7];

  WebPolicyConfig config;
  config.token = "0123456789abcdef0123456789abcdef";
  config.port = 6080;
  config.tls = setup & 1;
  config.listen = (setup & 0x20) ? "0.0.0.0" : "127.0.0.1";
  config.hostname = "labbox";
  config.allowed_origins = {"http://127.0.0.1:8000"};
  config.allowed_hosts = {"tunnel.example:8080"};
  const bool full = setup & 2;

  // the head, one-shot and as it trickles in
  HttpLimits limits;
  limits.max_head_bytes = 2048;  // small: the fuzzer reaches the limits
  limits.max_line_bytes = 512;
  limits.max_headers = 16;
  HttpRequest request;
  const HttpParseResult whole = ParseHttpRequestHead(input, limits, &request);
  HttpParseResult incremental;
  HttpRequest scratch;
  // as the front reads: the buffer so far is parsed again after every piece (at most 256
  // pieces are tried, then the rest arrives at once)
  size_t n = std::min(piece, input.size());
  for (int k = 0;; ++k) {
    incremental = ParseHttpRequestHead(input.substr(0, n), limits, &scratch);
    if (incremental.state != HttpParseState::kIncomplete || n == input.size()) break;
    n = k < 256 ? std::min(n + piece, input.size()) : input.size();
  }
  Require(incremental.state == whole.state);
  Require(incremental.status == whole.status);
  Require(incremental.head_bytes == whole.head_bytes);

  std::string_view rest = input;
  if (whole.state == HttpParseState::kComplete) {
    Require(whole.head_bytes >= 4 && whole.head_bytes <= input.size());
    Require(input.substr(whole.head_bytes - 4, 4) == "\r\n\r\n");
    Require(!request.path.empty() && request.path[0] == '/');
    const WebDecision d = DecideWebRequest(request, config, full);
    Require(d.body.find(config.token) == std::string::npos);
    Require(d.location.find(config.token) == std::string::npos);
    if (d.action == WebAction::kFile) Require(d.file.find("..") == std::string::npos);
    if (d.action == WebAction::kUpgrade) {
      const std::string* key = request.Header("sec-websocket-key");
      Require(key && IsValidWebSocketKey(*key));
      Require(d.websocket_accept.size() == 28);
      const std::string* host = request.Header("host");
      Require(host && HostAllowed(*host, config));
      if (const std::string* origin = request.Header("origin"))
        Require(OriginAllowed(*origin, *host, config));
    }
    if (!d.set_cookie.empty()) Require(d.action != WebAction::kRespond || d.status == 503);
    for (const auto& [name, value] : request.headers) {
      (void)CookieValue(value, "qscope_token_6080");
      (void)NormalizeOrigin(value);
    }
    (void)QueryParam(request.query, "token");
    rest = input.substr(whole.head_bytes);
  }

  // the frames after the head: any piece size gives the same result
  const Decoded a = Decode(rest, rest.empty() ? 1 : rest.size());
  const Decoded b = Decode(rest, piece);
  Require(a.ok == b.ok && a.code == b.code && a.closed == b.closed);
  Require(a.data == b.data);
  Require(a.events.size() == b.events.size());
  for (size_t i = 0; i < a.events.size(); ++i) {
    Require(a.events[i].type == b.events[i].type && a.events[i].payload == b.events[i].payload);
    Require(a.events[i].payload.size() <= 125);
  }
  Require(a.data.size() <= rest.size());
  if (!a.ok) Require(a.code >= 1000 && a.code < 1015);

  // what the server would send back is well-formed
  std::string frame;
  AppendWebSocketFrame(&frame, kWsBinary, a.data);
  Require(frame.size() >= a.data.size() + 2 && frame.size() <= a.data.size() + 10);
  std::string close;
  AppendWebSocketClose(&close, kWsCloseProtocolError, std::string(a.data.substr(0, 300)));
  Require(close.size() <= 127);
  return 0;
}
