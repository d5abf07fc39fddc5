// Options of the remote display (`qscope serve`) and their validation: addresses, ports, sizes,
// password files. Everything that can be rejected is rejected here, before any socket opens.
#pragma once

#include <stdexcept>
#include <string>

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

struct ServeOptions {
  std::string listen = "127.0.0.1";     // numeric IPv4/IPv6 address or "localhost"
  int port = 5900;                      // RFB + WebSocket port; 0 = any free port
  int web_port = 6080;                  // noVNC static files; 0 = any free port, -1 = none
  std::string password_file;            // full-control password (first line of the file)
  std::string view_only_password_file;  // view-only password (first line)
  int width = 1600;                     // initial framebuffer size in pixels
  int height = 1000;
  bool insecure = false;  // allow a non-loopback address without a password
  std::string web_root;   // noVNC directory; empty = /usr/share/novnc
  double max_fps = 60;    // frame rate cap while busy or settling (input is never delayed)
  int max_clients = 32;   // further connections are refused
  bool verbose = false;   // LibVNCServer's own log on stderr
};

// Passwords read from the option files (empty when not given).
struct ServePasswords {
  std::string full;
  std::string view_only;
};

// True for 127.0.0.0/8, ::1 and "localhost".
bool IsLoopbackAddress(const std::string& address);

// Parses "WxH" (each 64..8192). Throws ServeOptionError naming `flag`.
void ParseSize(const std::string& flag, const std::string& text, int* width, int* height);

// Reads the first line of a password file (trailing \r\n removed). Throws ServeOptionError for a
// missing, unreadable or empty file.
std::string ReadPasswordFile(const std::string& flag, const std::string& path);

// Checks ports, size, address and the loopback/password rule, reads the password files, and
// returns the passwords plus warnings to print (one line each, e.g. the --insecure warning, or
// that VNC authentication uses only the first 8 characters).
ServePasswords ValidateServeOptions(const ServeOptions& options, std::string* warnings);

}  // namespace qscope::serve
