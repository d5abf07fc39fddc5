#include "serve/serve_options.h"

#include <arpa/inet.h>
#include <sys/stat.h>

#include <fstream>
#include <regex>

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

std::string ReadPasswordFile(const std::string& flag, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ServeOptionError(flag, path, "cannot read the password file");
  std::string line;
  std::getline(in, line);
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.pop_back();
  if (line.empty()) throw ServeOptionError(flag, path, "the first line (the password) is empty");
  return line;
}

ServePasswords ValidateServeOptions(const ServeOptions& o, std::string* warnings) {
  auto warn = [&](const std::string& line) {
    if (warnings) *warnings += line + "\n";
  };
  if (o.port < 0 || o.port > 65535) {
    throw ServeOptionError("--port", std::to_string(o.port),
                           "must be in 0..65535 (0 = any free port)");
  }
  if (o.web_port < -1 || o.web_port > 65535) {
    throw ServeOptionError("--web-port", std::to_string(o.web_port),
                           "must be in 0..65535 (0 = any free port, -1 = no web client)");
  }
  if (o.port != 0 && o.port == o.web_port) {
    throw ServeOptionError("--web-port", std::to_string(o.web_port), "must differ from --port");
  }
  if (o.width < 64 || o.height < 64 || o.width > 8192 || o.height > 8192) {
    throw ServeOptionError("--size", std::to_string(o.width) + "x" + std::to_string(o.height),
                           "each side must be in 64..8192 pixels");
  }
  if (!(o.max_fps > 0 && o.max_fps <= 240)) {
    throw ServeOptionError("--max-fps", std::to_string(o.max_fps), "must be in (0, 240]");
  }
  in_addr v4{};
  in6_addr v6{};
  if (o.listen != "localhost" && inet_pton(AF_INET, o.listen.c_str(), &v4) != 1 &&
      inet_pton(AF_INET6, o.listen.c_str(), &v6) != 1) {
    throw ServeOptionError("--listen", o.listen,
                           "expected a numeric IPv4/IPv6 address or localhost");
  }
  ServePasswords p;
  if (!o.password_file.empty()) p.full = ReadPasswordFile("--password-file", o.password_file);
  if (!o.view_only_password_file.empty()) {
    p.view_only = ReadPasswordFile("--view-only-password-file", o.view_only_password_file);
  }
  // VNC authentication (DES) compares 8 bytes only, so two passwords equal in their first 8
  // characters cannot be told apart: the view-only one would grant full control.
  if (!p.full.empty() && !p.view_only.empty() && p.full.substr(0, 8) == p.view_only.substr(0, 8)) {
    throw ServeOptionError("--view-only-password-file", o.view_only_password_file,
                           "must differ from the full password in its first 8 characters");
  }
  for (const auto& [flag, path, pw] :
       {std::tuple{"--password-file", o.password_file, p.full},
        std::tuple{"--view-only-password-file", o.view_only_password_file, p.view_only}}) {
    if (pw.empty()) continue;
    if (pw.size() > 8)
      warn(std::string("warning: ") + flag +
           ": VNC authentication uses only the first 8 characters");
    struct stat st {};
    if (stat(path.c_str(), &st) == 0 && (st.st_mode & (S_IRGRP | S_IROTH))) {
      warn(std::string("warning: ") + flag + " " + path +
           " is readable by other users (chmod 600 it)");
    }
  }
  const bool loopback = IsLoopbackAddress(o.listen);
  const bool has_password = !p.full.empty() || !p.view_only.empty();
  if (!loopback && !has_password && !o.insecure) {
    throw ServeOptionError(
        "--listen", o.listen,
        "non-loopback address without --password-file; reach the server through an "
        "SSH tunnel instead, or add --insecure to serve it unprotected");
  }
  if (!loopback && !has_password) {
    warn("warning: --insecure: anyone who can reach " + o.listen +
         " can control this session (no password, no encryption, WebSocket Origin not checked)");
  } else if (!loopback) {
    warn(
        "warning: VNC traffic is not encrypted and the password check is weak (DES); prefer an SSH "
        "tunnel");
  }
  return p;
}

}  // namespace qscope::serve
