// The HTTP/1.1 request head as the web front accepts it (RFC 9112), parsed strictly: CRLF line
// ends only, no folded headers, no request bodies, bounded sizes. Pure functions, no sockets, so
// the parser can be unit-tested and fuzzed (tests/fuzz/fuzz_web_front.cpp).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace qscope::serve {

// How big one request head may be.
struct HttpLimits {
  size_t max_head_bytes = 16384;  // request line + headers + the blank line
  size_t max_line_bytes = 8192;   // any one line, the request line included
  int max_headers = 64;
};

struct HttpRequest {
  std::string method;     // "GET"
  std::string target;     // as sent: "/vnc.html?token=..."
  std::string path;       // the target before '?', percent-decoded: "/vnc.html"
  std::string query;      // after '?', still encoded; "" when there is none
  int version_minor = 1;  // HTTP/1.<version_minor>
  // Header names lower-case, values without surrounding blanks, in the order sent.
  std::vector<std::pair<std::string, std::string>> headers;

  // The first header named `name` (lower-case), or null.
  const std::string* Header(std::string_view name) const;
  int HeaderCount(std::string_view name) const;
  // True when header `name` is a comma list holding `token` (case-insensitive), e.g.
  // HeaderHasToken("connection", "upgrade") for "Connection: keep-alive, Upgrade".
  bool HeaderHasToken(std::string_view name, std::string_view token) const;
};

enum class HttpParseState { kIncomplete, kComplete, kError };

struct HttpParseResult {
  HttpParseState state = HttpParseState::kIncomplete;
  size_t head_bytes = 0;  // when complete: bytes of the head, the final blank line included
  int status = 0;         // when an error: the status to answer (400, 413, 414, 431, 501, 505)
  std::string why;        // when an error: a short reason for the answer's body
};

// Parses the request head at the start of `data` (more bytes may follow it). Incomplete while no
// blank line has arrived and the limits still allow one to come.
HttpParseResult ParseHttpRequestHead(std::string_view data, const HttpLimits& limits,
                                     HttpRequest* request);

// Percent-decoding ("%2e" -> "."); `plus_is_space` for query strings. False for a malformed
// escape or a decoded NUL.
bool PercentDecode(std::string_view in, bool plus_is_space, std::string* out);

// The value of parameter `name` in a query string "a=1&b=2" (decoded), or nullopt.
std::optional<std::string> QueryParam(std::string_view query, std::string_view name);

// The value of cookie `name` in a Cookie header "a=1; b=2", or nullopt.
std::optional<std::string> CookieValue(std::string_view cookie_header, std::string_view name);

// ASCII lower-case copy.
std::string ToLower(std::string_view s);

}  // namespace qscope::serve
