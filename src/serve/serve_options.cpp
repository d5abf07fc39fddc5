#include "serve/serve_options.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <functional>
#include <regex>
#include <tuple>

#include "serve/unique_fd.h"
#include "serve/web_policy.h"

namespace qscope::serve {

bool IsLoopbackAddress(const std::string& address) {
  if (address == "localhost") return true;
  in_addr v4{};
  if (inet_pton(AF_INET, address.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, address.c_str(), &v6) == 1) return IN6_IS_ADDR_LOOPBACK(&v6);
  return false;
}

void ParseSize(const std::string& flag, const std::string& text, int* width, int* height) {
  static const std::regex kSize("([0-9]{1,5})[xX]([0-9]{1,5})");
  std::smatch m;
  if (!std::regex_match(text, m, kSize))
    throw ServeOptionError(flag, text, "expected WxH, e.g. 1600x1000");
  const int w = std::stoi(m[1]), h = std::stoi(m[2]);
  if (w < 64 || h < 64 || w > 8192 || h > 8192) {
    throw ServeOptionError(flag, text, "each side must be in 64..8192 pixels");
  }
  *width = w;
  *height = h;
}

std::string ReadSmallFile(const std::string& flag, const std::string& path, size_t max_bytes,
                          const std::string& what) {
  // O_NONBLOCK: a FIFO put in place of the file must not block the open
  UniqueFd fd(open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY));
  if (!fd) throw ServeOptionError(flag, path, "cannot read the " + what + ": " + strerror(errno));
  struct stat st {};
  if (fstat(fd.get(), &st) != 0 || !S_ISREG(st.st_mode))
    throw ServeOptionError(flag, path, "the " + what + " is not a regular file");
  if (static_cast<size_t>(st.st_size) > max_bytes) {
    throw ServeOptionError(
        flag, path, "the " + what + " is larger than " + std::to_string(max_bytes) + " bytes");
  }
  std::string data;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fd.get(), buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      throw ServeOptionError(flag, path, "cannot read the " + what + ": " + strerror(errno));
    if (n == 0) break;
    data.append(buf, static_cast<size_t>(n));
    if (data.size() > max_bytes) {
      throw ServeOptionError(
          flag, path, "the " + what + " is larger than " + std::to_string(max_bytes) + " bytes");
    }
  }
  return data;
}

std::string ReadFirstLineOfSmallFile(const std::string& flag, const std::string& path,
                                     size_t max_bytes, const std::string& what) {
  std::string line = ReadSmallFile(flag, path, max_bytes, what);
  line = line.substr(0, line.find('\n'));
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.pop_back();
  if (line.empty())
    throw ServeOptionError(flag, path, "the first line of the " + what + " is empty");
  return line;
}

std::string ReadPasswordFile(const std::string& flag, const std::string& path) {
  return ReadFirstLineOfSmallFile(flag, path, 4096, "password file");
}

namespace {

void WarnIfReadableByOthers(const std::string& flag, const std::string& path,
                            const std::function<void(const std::string&)>& warn) {
  struct stat st {};
  if (stat(path.c_str(), &st) == 0 && (st.st_mode & (S_IRGRP | S_IROTH))) {
    warn("warning: " + flag + " " + path + " is readable by other users (chmod 600 it)");
  }
}

void CheckPort(const char* flag, int port) {
  if (port < -1 || port > 65535) {
    throw ServeOptionError(flag, std::to_string(port),
                           "must be in 0..65535 (0 = any free port, -1 = none)");
  }
}

}  // namespace

ServeSecrets ValidateServeOptions(const ServeOptions& o, std::string* warnings) {
  auto warn = [&](const std::string& line) {
    if (warnings) *warnings += line + "\n";
  };
  CheckPort("--web-port", o.web_port);
  CheckPort("--vnc-port", o.vnc_port);
  if (o.web_port == -1 && o.vnc_port == -1) {
    throw ServeOptionError("--web-port", "-1", "nothing left to serve (no --vnc-port either)");
  }
  if (o.vnc_port > 0 && o.vnc_port == o.web_port) {
    throw ServeOptionError("--vnc-port", std::to_string(o.vnc_port), "must differ from --web-port");
  }
  if (o.width < 64 || o.height < 64 || o.width > 8192 || o.height > 8192) {
    throw ServeOptionError("--size", std::to_string(o.width) + "x" + std::to_string(o.height),
                           "each side must be in 64..8192 pixels");
  }
  if (!(o.max_fps > 0 && o.max_fps <= 240)) {
    throw ServeOptionError("--max-fps", std::to_string(o.max_fps), "must be in (0, 240]");
  }
  if (o.max_viewers < 1 || o.max_viewers > 256) {
    throw ServeOptionError("--max-viewers", std::to_string(o.max_viewers), "must be in 1..256");
  }
  in_addr v4{};
  in6_addr v6{};
  if (o.listen != "localhost" && inet_pton(AF_INET, o.listen.c_str(), &v4) != 1 &&
      inet_pton(AF_INET6, o.listen.c_str(), &v6) != 1) {
    throw ServeOptionError("--listen", o.listen,
                           "expected a numeric IPv4/IPv6 address or localhost");
  }
  for (const std::string& origin : o.allow_origins) {
    if (NormalizeOrigin(origin).empty()) {
      throw ServeOptionError("--allow-origin", origin,
                             "expected scheme://host[:port], e.g. http://127.0.0.1:8000");
    }
  }
  for (const std::string& host : o.allow_hosts) {
    std::string h;
    int p = 0;
    if (!ParseHostHeader(host, false, &h, &p))
      throw ServeOptionError("--allow-host", host, "expected a host name with an optional :port");
  }
  const bool tls = !o.tls_cert.empty() || !o.tls_key.empty();
  if (tls) {
    if (o.tls_cert.empty())
      throw ServeOptionError("--tls-key", o.tls_key, "needs --tls-cert as well");
    if (o.tls_key.empty())
      throw ServeOptionError("--tls-cert", o.tls_cert, "needs --tls-key as well");
    if (o.web_port == -1)
      throw ServeOptionError("--tls-cert", o.tls_cert, "needs the web front (--web-port)");
    ReadSmallFile("--tls-cert", o.tls_cert, 1 << 20, "certificate file");
    ReadSmallFile("--tls-key", o.tls_key, 1 << 20, "key file");
    WarnIfReadableByOthers("--tls-key", o.tls_key, warn);
  }

  ServeSecrets s;
  if (o.no_token && !o.insecure) {
    throw ServeOptionError("--no-token", "",
                           "only with --insecure (any page or program that can "
                           "reach the port could then drive the session)");
  }
  if (o.no_token && !o.token_file.empty())
    throw ServeOptionError("--token-file", o.token_file, "cannot be combined with --no-token");
  if (o.web_port != -1 && !o.no_token) {
    if (!o.token_file.empty()) {
      s.token = ReadTokenFile("--token-file", o.token_file);
      WarnIfReadableByOthers("--token-file", o.token_file, warn);
    } else {
      s.token = GenerateToken();
    }
  }
  if (!o.password_file.empty()) s.full = ReadPasswordFile("--password-file", o.password_file);
  if (!o.view_only_password_file.empty()) {
    s.view_only = ReadPasswordFile("--view-only-password-file", o.view_only_password_file);
  }
  // VNC authentication (DES) compares 8 bytes only, so two passwords equal in their first 8
  // characters cannot be told apart: the view-only one would grant full control.
  if (!s.full.empty() && !s.view_only.empty() && s.full.substr(0, 8) == s.view_only.substr(0, 8)) {
    throw ServeOptionError("--view-only-password-file", o.view_only_password_file,
                           "must differ from the full password in its first 8 characters");
  }
  for (const auto& [flag, path, pw] :
       {std::tuple{"--password-file", o.password_file, s.full},
        std::tuple{"--view-only-password-file", o.view_only_password_file, s.view_only}}) {
    if (pw.empty()) continue;
    if (pw.size() > 8)
      warn(std::string("warning: ") + flag +
           ": VNC authentication uses only the first 8 characters");
    WarnIfReadableByOthers(flag, path, warn);
  }

  const bool loopback = IsLoopbackAddress(o.listen);
  const bool has_password = !s.full.empty() || !s.view_only.empty();
  if (!loopback && o.web_port != -1 && !tls && !o.insecure) {
    throw ServeOptionError(
        "--listen", o.listen,
        "non-loopback address without TLS: the token and the whole session would cross the "
        "network in clear; add --tls-cert/--tls-key, reach the server through an SSH tunnel "
        "instead, or add --insecure");
  }
  if (!loopback && o.vnc_port != -1 && !has_password && !o.insecure) {
    throw ServeOptionError(
        "--listen", o.listen,
        "non-loopback address with the native VNC port (--vnc-port) but without "
        "--password-file; reach it through an SSH tunnel instead, or add --insecure");
  }
  if (o.no_token) {
    warn("warning: --no-token --insecure: any page or program that can reach port " +
         std::to_string(o.web_port) + " can watch and control this session");
  }
  if (!loopback && o.web_port != -1 && !tls) {
    warn("warning: --insecure: the web session to " + o.listen +
         " is not encrypted (the token can be read on the network)");
  }
  if (!loopback && o.vnc_port != -1) {
    warn(has_password ? "warning: the native VNC port is not encrypted and its password check is "
                        "weak (DES, 8 characters); prefer an SSH tunnel"
                      : "warning: --insecure: anyone who can reach " + o.listen +
                            " can control this session through the native VNC port (no password)");
  }
  return s;
}

}  // namespace qscope::serve
