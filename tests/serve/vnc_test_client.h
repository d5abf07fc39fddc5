// A small libvncclient wrapper for the serve tests and the serve benchmark: connect (optionally
// with a password), pump messages, read the client-side framebuffer, send pointer/key events,
// and count the bytes the kernel received on the socket (TCP_INFO), for idle bandwidth checks.
#pragma once

#include <linux/tcp.h>
#include <rfb/rfbclient.h>
#include <sys/socket.h>

#include <chrono>
#include <cstdarg>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

namespace qscope::serve::testing {

inline void QuietClientLog(const char*, ...) {}

class VncTestClient {
 public:
  // encodings: lossless by default so pixels can be compared exactly with the server's.
  explicit VncTestClient(std::string encodings = "zrle copyrect raw")
      : encodings_(std::move(encodings)) {
    rfbClientLog = QuietClientLog;
    rfbClientErr = QuietClientLog;
  }
  ~VncTestClient() { Close(); }
  VncTestClient(const VncTestClient&) = delete;
  VncTestClient& operator=(const VncTestClient&) = delete;

  // Connects and completes the handshake (and authentication). False when refused.
  bool Connect(int port, const std::string& password = "", const std::string& host = "127.0.0.1") {
    Close();
    client_ = rfbGetClient(8, 3, 4);
    client_->serverHost = strdup(host.c_str());
    client_->serverPort = port;
    client_->appData.encodingsString = encodings_.c_str();
    client_->appData.useRemoteCursor = TRUE;  // cursor as pseudo-encoding: pixels stay clean
    client_->appData.shareDesktop = TRUE;
    client_->canHandleNewFBSize = TRUE;
    password_ = password;
    rfbClientSetClientData(client_, &kTag, this);
    client_->GetPassword = [](rfbClient* c) -> char* {
      auto* self = static_cast<VncTestClient*>(rfbClientGetClientData(c, &kTag));
      return strdup(self->password_.c_str());
    };
    client_->GotFrameBufferUpdate = [](rfbClient* c, int, int, int, int) {
      auto* self = static_cast<VncTestClient*>(rfbClientGetClientData(c, &kTag));
      ++self->rects_received_;
    };
    client_->FinishedFrameBufferUpdate = [](rfbClient* c) {
      auto* self = static_cast<VncTestClient*>(rfbClientGetClientData(c, &kTag));
      ++self->updates_received_;
      if (self->on_update_) self->on_update_();
    };
    if (!rfbInitClient(client_, nullptr, nullptr)) {  // frees the client on failure
      client_ = nullptr;
      return false;
    }
    return true;
  }

  void Close() {
    if (client_) {
      if (client_->frameBuffer) free(client_->frameBuffer);
      client_->frameBuffer = nullptr;
      rfbClientCleanup(client_);
      client_ = nullptr;
    }
  }

  bool connected() const { return client_ != nullptr; }
  rfbClient* raw() { return client_; }

  // Handles server messages for up to `ms` milliseconds. False when the connection broke.
  bool Pump(int ms) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    while (client_) {
      const auto left = std::chrono::duration_cast<std::chrono::microseconds>(
          end - std::chrono::steady_clock::now());
      if (left.count() <= 0) return true;
      const int n =
          WaitForMessage(client_, static_cast<unsigned>(std::min<long>(left.count(), 50000)));
      if (n < 0) return false;
      if (n > 0 && !HandleRFBServerMessage(client_)) return false;
      // libvncclient reads ahead into its own buffer; select() does not see those bytes
      while (client_->buffered > 0) {
        if (!HandleRFBServerMessage(client_)) return false;
      }
    }
    return false;
  }

  // Pumps until `done()` or `timeout_ms`; returns done().
  bool PumpUntil(const std::function<bool()>& done, int timeout_ms) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (!done()) {
      if (std::chrono::steady_clock::now() > end) return false;
      if (!Pump(20)) return done();
    }
    return true;
  }

  int width() const { return client_ ? client_->width : 0; }
  int height() const { return client_ ? client_->height : 0; }
  // RGB of a pixel in the client's framebuffer (bytes R, G, B, X in this client's format).
  uint32_t Rgb(int x, int y) const {
    const uint8_t* p = client_->frameBuffer + (static_cast<size_t>(y) * client_->width + x) * 4;
    return p[0] << 16 | p[1] << 8 | p[2];
  }
  // The framebuffer as RGBA bytes (alpha forced to 255).
  std::vector<uint8_t> Pixels() const {
    std::vector<uint8_t> out(client_->frameBuffer,
                             client_->frameBuffer + static_cast<size_t>(width()) * height() * 4);
    for (size_t i = 3; i < out.size(); i += 4) out[i] = 255;
    return out;
  }

  bool Pointer(int x, int y, int mask) { return SendPointerEvent(client_, x, y, mask); }
  bool Click(int x, int y) { return Pointer(x, y, 0) && Pointer(x, y, 1) && Pointer(x, y, 0); }
  bool Key(uint32_t keysym, bool down) {
    return SendKeyEvent(client_, keysym, down ? TRUE : FALSE);
  }
  bool RequestSize(int w, int h) {
    return SendExtDesktopSize(client_, static_cast<uint16_t>(w), static_cast<uint16_t>(h));
  }

  long updates_received() const { return updates_received_; }
  long rects_received() const { return rects_received_; }
  void set_on_update(std::function<void()> f) { on_update_ = std::move(f); }

  // Bytes the kernel has received on this connection so far (TCP_INFO), -1 if unknown.
  long long BytesReceived() const {
    if (!client_) return -1;
    tcp_info info{};
    socklen_t len = sizeof info;
    if (getsockopt(client_->sock, IPPROTO_TCP, TCP_INFO, &info, &len) != 0) return -1;
    return static_cast<long long>(info.tcpi_bytes_received);
  }

 private:
  static inline int kTag = 0;
  std::string encodings_;
  std::string password_;
  rfbClient* client_ = nullptr;
  long updates_received_ = 0;
  long rects_received_ = 0;
  std::function<void()> on_update_;
};

}  // namespace qscope::serve::testing
