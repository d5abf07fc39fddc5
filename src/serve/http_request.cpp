#include "serve/http_request.h"

namespace qscope::serve {
namespace {

bool IsTokenChar(unsigned char c) {
  if ((c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z')) return true;
  switch (c) {
    case '!':
    case '#':
    case '$':
    case '%':
    case '&':
    case '\'':
    case '*':
    case '+':
    case '-':
    case '.':
    case '^':
    case '_':
    case '`':
    case '|':
    case '~':
      return true;
    default:
      return false;
  }
}

// field-value bytes: visible ASCII, blanks and obs-text; no control characters
bool IsFieldValueChar(unsigned char c) { return c == '\t' || (c >= 0x20 && c != 0x7f); }

std::string_view TrimBlanks(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

HttpParseResult Error(int status, std::string why) {
  HttpParseResult r;
  r.state = HttpParseState::kError;
  r.status = status;
  r.why = std::move(why);
  return r;
}

bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

HttpParseResult ParseRequestLine(std::string_view line, HttpRequest* req) {
  const size_t sp1 = line.find(' ');
  if (sp1 == std::string_view::npos || sp1 == 0) return Error(400, "malformed request line");
  const size_t sp2 = line.find(' ', sp1 + 1);
  if (sp2 == std::string_view::npos || sp2 == sp1 + 1 || line.find(' ', sp2 + 1) != line.npos)
    return Error(400, "malformed request line");
  const std::string_view method = line.substr(0, sp1);
  const std::string_view target = line.substr(sp1 + 1, sp2 - sp1 - 1);
  const std::string_view version = line.substr(sp2 + 1);
  for (unsigned char c : method) {
    if (!IsTokenChar(c)) return Error(400, "malformed method");
  }
  if (version.size() != 8 || version.substr(0, 5) != "HTTP/" || version[6] != '.' ||
      version[5] < '0' || version[5] > '9' || version[7] < '0' || version[7] > '9') {
    return Error(400, "malformed HTTP version");
  }
  if (version[5] != '1' || (version[7] != '0' && version[7] != '1'))
    return Error(505, "only HTTP/1.0 and HTTP/1.1 are spoken here");
  if (target.empty() || target[0] != '/') return Error(400, "the target must be a path");
  for (unsigned char c : target) {
    if (c <= 0x20 || c >= 0x7f) return Error(400, "malformed target");
  }
  req->method = std::string(method);
  req->target = std::string(target);
  req->version_minor = version[7] - '0';
  const size_t q = target.find('?');
  std::string_view raw_path = target.substr(0, q);
  if (const size_t hash = raw_path.find('#'); hash != raw_path.npos)
    raw_path = raw_path.substr(0, hash);
  if (q != std::string_view::npos) {
    std::string_view query = target.substr(q + 1);
    query = query.substr(0, query.find('#'));
    req->query = std::string(query);
  }
  if (!PercentDecode(raw_path, false, &req->path)) return Error(400, "malformed percent escape");
  return {};
}

}  // namespace

std::string ToLower(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

const std::string* HttpRequest::Header(std::string_view name) const {
  for (const auto& [n, v] : headers) {
    if (n == name) return &v;
  }
  return nullptr;
}

int HttpRequest::HeaderCount(std::string_view name) const {
  int count = 0;
  for (const auto& h : headers) count += h.first == name;
  return count;
}

bool HttpRequest::HeaderHasToken(std::string_view name, std::string_view token) const {
  for (const auto& [n, v] : headers) {
    if (n != name) continue;
    std::string_view rest = v;
    while (!rest.empty()) {
      const size_t comma = rest.find(',');
      if (EqualsIgnoreCase(TrimBlanks(rest.substr(0, comma)), token)) return true;
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
  }
  return false;
}

HttpParseResult ParseHttpRequestHead(std::string_view data, const HttpLimits& limits,
                                     HttpRequest* request) {
  *request = HttpRequest{};
  size_t pos = 0;
  bool first = true;
  for (;;) {
    // Errors are reported in the order their bytes arrive (the earliest offending byte wins),
    // so that a head parsed whole gets the same answer as one read piece by piece.
    const size_t end = data.find("\r\n", pos);
    const bool complete = end != std::string_view::npos;
    const size_t line_end = complete ? end : data.size();
    size_t error_at = std::string_view::npos;
    HttpParseResult error;
    auto consider = [&](size_t at, int status, const char* why) {
      if (at < error_at) {
        error_at = at;
        error = Error(status, why);
      }
    };
    const std::string_view so_far = data.substr(pos, line_end - pos);
    if (const size_t lf = so_far.find('\n'); lf != so_far.npos) consider(pos + lf, 400, "bare LF");
    // a CR before the line's CRLF is bare once the byte after it is known
    if (const size_t cr = so_far.find('\r'); cr != so_far.npos && pos + cr + 1 < data.size())
      consider(pos + cr + 1, 400, "bare CR");
    // a CR that ends the bytes so far may be the start of the line's CRLF: not counted yet
    size_t line_bytes = line_end - pos;
    if (!complete && line_bytes > 0 && data.back() == '\r') --line_bytes;
    if (line_bytes > limits.max_line_bytes) {
      consider(pos + limits.max_line_bytes, first ? 414 : 431,
               first ? "request line too long" : "header line too long");
    }
    if (limits.max_head_bytes < (complete ? end + 2 : data.size()))
      consider(limits.max_head_bytes, 431, "request head too large");
    if (error_at != std::string_view::npos) return error;
    if (!complete) return {};
    const std::string_view line = data.substr(pos, end - pos);
    pos = end + 2;
    if (first) {
      if (line.empty()) return Error(400, "empty request line");
      if (HttpParseResult r = ParseRequestLine(line, request); r.state == HttpParseState::kError)
        return r;
      first = false;
      continue;
    }
    if (line.empty()) break;  // the end of the head
    if (line[0] == ' ' || line[0] == '\t') return Error(400, "folded header lines");
    const size_t colon = line.find(':');
    if (colon == std::string_view::npos || colon == 0) return Error(400, "malformed header");
    for (unsigned char c : line.substr(0, colon)) {
      if (!IsTokenChar(c)) return Error(400, "malformed header name");
    }
    const std::string_view value = TrimBlanks(line.substr(colon + 1));
    for (unsigned char c : value) {
      if (!IsFieldValueChar(c)) return Error(400, "control character in a header");
    }
    if (static_cast<int>(request->headers.size()) >= limits.max_headers)
      return Error(431, "too many headers");
    request->headers.emplace_back(ToLower(line.substr(0, colon)), std::string(value));
  }
  const int hosts = request->HeaderCount("host");
  if (hosts > 1) return Error(400, "more than one Host header");
  if (hosts == 0 && request->version_minor == 1) return Error(400, "no Host header");
  if (request->Header("transfer-encoding")) return Error(501, "request bodies are not accepted");
  for (const auto& [n, v] : request->headers) {
    if (n == "content-length" && v != "0") return Error(413, "request bodies are not accepted");
  }
  HttpParseResult done;
  done.state = HttpParseState::kComplete;
  done.head_bytes = pos;
  return done;
}

bool PercentDecode(std::string_view in, bool plus_is_space, std::string* out) {
  out->clear();
  out->reserve(in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    const char c = in[i];
    if (c == '%') {
      if (i + 2 >= in.size()) return false;
      const int hi = HexValue(in[i + 1]), lo = HexValue(in[i + 2]);
      if (hi < 0 || lo < 0) return false;
      const char decoded = static_cast<char>(hi * 16 + lo);
      if (decoded == '\0') return false;
      out->push_back(decoded);
      i += 2;
    } else if (c == '+' && plus_is_space) {
      out->push_back(' ');
    } else {
      out->push_back(c);
    }
  }
  return true;
}

std::optional<std::string> QueryParam(std::string_view query, std::string_view name) {
  while (!query.empty()) {
    const size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    const size_t eq = pair.find('=');
    std::string key;
    if (PercentDecode(pair.substr(0, eq), true, &key) && key == name) {
      std::string value;
      if (eq == std::string_view::npos) return value;
      if (PercentDecode(pair.substr(eq + 1), true, &value)) return value;
      return std::nullopt;
    }
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
  return std::nullopt;
}

std::optional<std::string> CookieValue(std::string_view header, std::string_view name) {
  while (!header.empty()) {
    const size_t semi = header.find(';');
    const std::string_view pair = TrimBlanks(header.substr(0, semi));
    const size_t eq = pair.find('=');
    if (eq != std::string_view::npos && pair.substr(0, eq) == name) {
      std::string_view value = pair.substr(eq + 1);
      if (value.size() >= 2 && value.front() == '"' && value.back() == '"')
        value = value.substr(1, value.size() - 2);
      return std::string(value);
    }
    if (semi == std::string_view::npos) break;
    header.remove_prefix(semi + 1);
  }
  return std::nullopt;
}

}  // namespace qscope::serve
