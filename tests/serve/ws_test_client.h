// Test-side clients of the web front, written apart from the server code they test:
//   TestConnection  a raw TCP connection, optionally TLS (GnuTLS client, no verification), that
//                   sends bytes and reads with timeouts;
//   MaskedFrame / ParseServerFrames  WebSocket framing as a client does it (RFC 6455 5.2);
//   WsBridge        a loopback TCP port that carries one libvncclient connection over the
//                   WebSocket front, so the VNC tests run through the browsers' path too.
#pragma once

#include <arpa/inet.h>
#include <gnutls/gnutls.h>
#include <linux/tcp.h>  // (not netinet/tcp.h: vnc_test_client.h needs linux/tcp.h)
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace qscope::serve::testing {

class TestConnection {
 public:
  TestConnection() = default;
  ~TestConnection() { Close(); }
  TestConnection(const TestConnection&) = delete;
  TestConnection& operator=(const TestConnection&) = delete;

  bool Connect(int port, bool tls = false) {
    Close();
    fd_ = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) return false;
    const int one = 1;
    setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    if (!tls) return true;
    gnutls_certificate_allocate_credentials(&credentials_);
    gnutls_init(&session_, GNUTLS_CLIENT);
    gnutls_set_default_priority(session_);
    gnutls_credentials_set(session_, GNUTLS_CRD_CERTIFICATE, credentials_);
    gnutls_transport_set_int(session_, fd_);
    gnutls_handshake_set_timeout(session_, 10000);
    int r;
    do {
      r = gnutls_handshake(session_);
    } while (r < 0 && !gnutls_error_is_fatal(r));
    return r == 0;
  }

  void Close() {
    if (session_) {
      gnutls_deinit(session_);
      session_ = nullptr;
    }
    if (credentials_) {
      gnutls_certificate_free_credentials(credentials_);
      credentials_ = nullptr;
    }
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
  }

  bool Send(const std::string& data) {
    size_t done = 0;
    while (done < data.size()) {
      const ssize_t n = session_ ? gnutls_record_send(session_, data.data() + done,
                                                      std::min<size_t>(data.size() - done, 16384))
                                 : send(fd_, data.data() + done, data.size() - done, MSG_NOSIGNAL);
      if (n <= 0) return false;
      done += static_cast<size_t>(n);
    }
    return true;
  }

  // Bytes that arrive within `timeout_ms`: > 0 read into `out`, 0 at the end, -1 on timeout or
  // error.
  long Receive(std::string* out, int timeout_ms) {
    char buf[65536];
    if (!(session_ && gnutls_record_check_pending(session_) > 0)) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, timeout_ms) <= 0) return -1;
    }
    const ssize_t n =
        session_ ? gnutls_record_recv(session_, buf, sizeof buf) : recv(fd_, buf, sizeof buf, 0);
    if (n == 0 || (session_ && n == GNUTLS_E_PREMATURE_TERMINATION)) return 0;
    if (n < 0) return session_ && n == GNUTLS_E_AGAIN ? -1 : 0;
    out->append(buf, static_cast<size_t>(n));
    return n;
  }

  // Reads until `done(buffer)`, the end of the stream, or `timeout_ms`; returns what came.
  std::string ReadUntil(const std::function<bool(const std::string&)>& done, int timeout_ms,
                        bool* ended = nullptr) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    if (ended) *ended = false;
    while (!done(buffer_)) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            end - std::chrono::steady_clock::now())
                            .count();
      if (left <= 0) break;
      const long n = Receive(&buffer_, static_cast<int>(left));
      if (n == 0) {
        if (ended) *ended = true;
        break;
      }
    }
    return buffer_;
  }
  // Everything until the server closes (or the timeout); `ended` says whether it closed.
  std::string ReadToEnd(int timeout_ms, bool* ended = nullptr) {
    return ReadUntil([](const std::string&) { return false; }, timeout_ms, ended);
  }
  // The HTTP response head (up to the blank line), leaving what follows in the buffer.
  std::string ReadHead(int timeout_ms) {
    ReadUntil([](const std::string& b) { return b.find("\r\n\r\n") != std::string::npos; },
              timeout_ms);
    const size_t end = buffer_.find("\r\n\r\n");
    if (end == std::string::npos) return "";
    std::string head = buffer_.substr(0, end + 4);
    buffer_.erase(0, end + 4);
    return head;
  }
  std::string& buffer() { return buffer_; }
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
  gnutls_session_t session_ = nullptr;
  gnutls_certificate_credentials_t credentials_ = nullptr;
  std::string buffer_;
};

inline int StatusOf(const std::string& head) {
  return head.size() > 12 && head.rfind("HTTP/1.1 ", 0) == 0 ? std::atoi(head.c_str() + 9) : -1;
}

// A GET request head (HTTP/1.1) with the given extra header lines.
inline std::string GetRequest(int port, const std::string& target, const std::string& extra = "",
                              const std::string& host = "") {
  return "GET " + target +
         " HTTP/1.1\r\nHost: " + (host.empty() ? "127.0.0.1:" + std::to_string(port) : host) +
         "\r\n" + extra + "\r\n";
}

// A WebSocket upgrade request; `origin` empty: no Origin header.
inline std::string UpgradeRequest(int port, const std::string& target, const std::string& origin,
                                  const std::string& extra = "") {
  std::string h =
      "Upgrade: websocket\r\nConnection: Upgrade\r\n"
      "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n";
  if (!origin.empty()) h += "Origin: " + origin + "\r\n";
  return GetRequest(port, target, h + extra);
}

// A client frame: `b0` is FIN/RSV/opcode; masked unless `masked` is false. `declared` > 0 puts
// that length in the header whatever the payload holds (for lying frames).
inline std::string MaskedFrame(uint8_t b0, const std::string& payload, bool masked = true,
                               uint64_t declared = 0) {
  static std::mt19937 rng(12345);
  std::string f;
  f.push_back(static_cast<char>(b0));
  const uint64_t n = declared ? declared : payload.size();
  const char mask_bit = masked ? static_cast<char>(0x80) : 0;
  if (n < 126) {
    f.push_back(static_cast<char>(mask_bit | static_cast<char>(n)));
  } else if (n < 65536) {
    f.push_back(static_cast<char>(mask_bit | 126));
    f.push_back(static_cast<char>(n >> 8));
    f.push_back(static_cast<char>(n));
  } else {
    f.push_back(static_cast<char>(mask_bit | 127));
    for (int s = 56; s >= 0; s -= 8) f.push_back(static_cast<char>(n >> s));
  }
  uint8_t mask[4] = {0, 0, 0, 0};
  if (masked) {
    for (auto& m : mask) m = static_cast<uint8_t>(rng());
    f.append(reinterpret_cast<const char*>(mask), 4);
  }
  for (size_t i = 0; i < payload.size(); ++i)
    f.push_back(static_cast<char>(payload[i] ^ mask[i % 4]));
  return f;
}
inline std::string BinaryFrame(const std::string& payload) { return MaskedFrame(0x82, payload); }

struct ServerFrame {
  uint8_t opcode = 0;
  bool fin = false;
  std::string payload;
};

// Takes the complete server frames off the front of `buffer`. False when a frame is malformed
// (masked, or an impossible length).
inline bool ParseServerFrames(std::string* buffer, std::vector<ServerFrame>* frames) {
  for (;;) {
    const std::string& b = *buffer;
    if (b.size() < 2) return true;
    const auto b0 = static_cast<uint8_t>(b[0]), b1 = static_cast<uint8_t>(b[1]);
    if (b1 & 0x80) return false;  // servers do not mask
    uint64_t n = b1 & 0x7f;
    size_t at = 2;
    if (n == 126) {
      if (b.size() < 4) return true;
      n = static_cast<uint64_t>(static_cast<uint8_t>(b[2])) << 8 | static_cast<uint8_t>(b[3]);
      at = 4;
    } else if (n == 127) {
      if (b.size() < 10) return true;
      n = 0;
      for (int i = 0; i < 8; ++i) n = n << 8 | static_cast<uint8_t>(b[2 + i]);
      if (n > (64u << 20)) return false;
      at = 10;
    }
    if (b.size() < at + n) return true;
    frames->push_back(ServerFrame{static_cast<uint8_t>(b0 & 0x0f), (b0 & 0x80) != 0,
                                  b.substr(at, static_cast<size_t>(n))});
    buffer->erase(0, at + static_cast<size_t>(n));
  }
}

// The close code of a close frame (1005 when it has none).
inline int CloseCode(const ServerFrame& f) {
  if (f.payload.size() < 2) return 1005;
  return static_cast<uint8_t>(f.payload[0]) << 8 | static_cast<uint8_t>(f.payload[1]);
}

// A loopback port whose one connection is carried over the web front's WebSocket: bytes from the
// local client become masked binary frames, binary frames from the server become bytes. Pongs
// answer pings. `ws_target` carries the token ("/websockify?token=...").
class WsBridge {
 public:
  WsBridge(int web_port, std::string ws_target, std::string origin, bool tls = false)
      : web_port_(web_port), target_(std::move(ws_target)), origin_(std::move(origin)), tls_(tls) {
    listen_fd_ = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
    listen(listen_fd_, 1);
    socklen_t len = sizeof addr;
    getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
    port_ = ntohs(addr.sin_port);
    thread_ = std::thread([this] { Run(); });
  }
  ~WsBridge() {
    stop_ = true;
    shutdown(listen_fd_, SHUT_RDWR);
    thread_.join();
    close(listen_fd_);
  }
  int port() const { return port_; }
  int upgrade_status() const { return status_.load(); }

 private:
  void Run() {
    pollfd lp{listen_fd_, POLLIN, 0};
    while (!stop_ && poll(&lp, 1, 100) == 0) {
    }
    if (stop_) return;
    const int local = accept(listen_fd_, nullptr, nullptr);
    if (local < 0) return;
    TestConnection ws;
    if (ws.Connect(web_port_, tls_) && ws.Send(UpgradeRequest(web_port_, target_, origin_))) {
      status_ = StatusOf(ws.ReadHead(10000));
    }
    if (status_ != 101) {
      close(local);
      return;
    }
    std::string& in = ws.buffer();
    std::vector<ServerFrame> frames;
    char buf[65536];
    while (!stop_) {
      frames.clear();
      if (!ParseServerFrames(&in, &frames)) break;
      bool closed = false;
      for (const ServerFrame& f : frames) {
        if (f.opcode == 0x2 || f.opcode == 0x0) {
          if (send(local, f.payload.data(), f.payload.size(), MSG_NOSIGNAL) < 0) closed = true;
        } else if (f.opcode == 0x9) {
          ws.Send(MaskedFrame(0x8A, f.payload));
        } else if (f.opcode == 0x8) {
          closed = true;
        }
      }
      if (closed) break;
      pollfd fds[2] = {{local, POLLIN, 0}, {ws.fd(), POLLIN, 0}};
      if (poll(fds, 2, 50) < 0) break;
      if (fds[0].revents & (POLLIN | POLLHUP)) {
        const ssize_t n = recv(local, buf, sizeof buf, 0);
        if (n <= 0) break;
        if (!ws.Send(BinaryFrame(std::string(buf, static_cast<size_t>(n))))) break;
      }
      if (fds[1].revents & (POLLIN | POLLHUP)) {
        if (ws.Receive(&in, 0) == 0) break;
      } else if (tls_) {
        ws.Receive(&in, 0);  // records buffered inside GnuTLS
      }
    }
    close(local);
  }

  int web_port_;
  std::string target_, origin_;
  bool tls_;
  int listen_fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<int> status_{0};
  std::thread thread_;
};

}  // namespace qscope::serve::testing
