#include "serve/viewer_relay.h"

#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <vector>

#include "serve/websocket.h"

namespace qscope::serve {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

constexpr size_t kMaxToViewer = 8 << 20;   // bytes queued for the viewer; beyond, stop reading
constexpr size_t kMaxToServer = 1 << 20;   // bytes queued for LibVNCServer
constexpr size_t kMaxBeforeServer = 4096;  // bytes a viewer may send before the server spoke
constexpr size_t kRfbVersionBytes = 12;    // "RFB 003.008\n"
constexpr int kCloseLingerMs = 2000;       // after our close frame, wait this long for theirs

// A byte queue: append at the back, consume from the front.
class ByteQueue {
 public:
  void Append(std::string_view s) { data_.append(s); }
  std::string& raw() { return data_; }  // to append in place (frames)
  const char* front() const { return data_.data() + offset_; }
  size_t size() const { return data_.size() - offset_; }
  bool empty() const { return size() == 0; }
  void Consume(size_t n) {
    offset_ += n;
    if (offset_ == data_.size()) {
      data_.clear();
      offset_ = 0;
    } else if (offset_ > (64 << 10) && offset_ > data_.size() / 2) {
      data_.erase(0, offset_);
      offset_ = 0;
    }
  }

 private:
  std::string data_;
  size_t offset_ = 0;
};

bool LooksLikeHttp(std::string_view first4) {
  for (const char* m : {"GET ", "HEAD", "POST", "PUT ", "OPTI", "DELE", "PATC", "CONN", "TRAC"}) {
    if (first4 == m) return true;
  }
  return false;
}

class Relay {
 public:
  Relay(ByteStream& viewer, ViewerFraming framing, UniqueFd vnc, const RelayLimits& limits,
        const std::atomic<bool>& stop, RelayCounters* counters)
      : viewer_(viewer),
        websocket_(framing == ViewerFraming::kWebSocket),
        vnc_(std::move(vnc)),
        limits_(limits),
        stop_(stop),
        counters_(counters),
        decoder_(WebSocketLimits{limits.max_websocket_frame, limits.max_websocket_frame}) {}

  RelayOutcome Run(const std::string& initial) {
    const auto now = Clock::now();
    last_from_viewer_ = last_write_progress_ = now;
    if (!initial.empty()) FromViewer(initial.data(), initial.size());
    std::vector<char> buffer(64 << 10);
    while (!finished_) {
      if (stop_ && !closing_)
        Close(kWsCloseGoingAway, "the server is stopping", RelayEnd::kStopped);
      if (closing_ && to_viewer_.empty()) {
        // everything said; over WebSocket linger briefly for the viewer's close (or hang-up)
        if (!websocket_ || viewer_eof_ || decoder_.closed() || decoder_.failed()) break;
      }
      pollfd fds[2] = {{viewer_.fd(), 0, 0}, {vnc_.get(), 0, 0}};
      if (!viewer_eof_ && to_server_.size() < kMaxToServer) fds[0].events |= POLLIN;
      if (!to_viewer_.empty() || viewer_.ReadWantsWrite()) fds[0].events |= POLLOUT;
      if (vnc_ && !closing_ && !server_eof_ && to_viewer_.size() < kMaxToViewer)
        fds[1].events |= POLLIN;
      if (vnc_ && server_spoke_ && !to_server_.empty()) fds[1].events |= POLLOUT;
      if (!vnc_) fds[1].fd = -1;
      const int timeout = viewer_.Buffered() ? 0 : 250;
      if (poll(fds, 2, timeout) < 0 && errno != EINTR) {
        End(RelayEnd::kViewerClosed, "poll failed");
        break;
      }
      if ((fds[0].revents & (POLLIN | POLLHUP | POLLERR)) || viewer_.Buffered()) ReadViewer(buffer);
      if (!finished_ && vnc_ && (fds[1].revents & (POLLIN | POLLHUP | POLLERR))) ReadServer(buffer);
      if (!finished_ && !to_viewer_.empty()) WriteViewer();
      if (!finished_ && vnc_ && server_spoke_ && !to_server_.empty()) WriteServer();
      if (!finished_) CheckTimers();
    }
    viewer_.CloseNotify();
    outcome_.bytes_to_viewer = to_viewer_bytes_;
    outcome_.bytes_from_viewer = from_viewer_bytes_;
    return outcome_;
  }

 private:
  void End(RelayEnd end, std::string detail) {
    if (!ended_) {
      outcome_.end = end;
      outcome_.detail = std::move(detail);
      ended_ = true;
    }
    finished_ = true;
  }

  // Ends after what is queued for the viewer has gone out (WebSocket: with a close frame).
  void Close(uint16_t code, const std::string& reason, RelayEnd end) {
    if (!ended_) {
      outcome_.end = end;
      outcome_.detail = reason;
      ended_ = true;
    }
    vnc_.Reset();  // LibVNCServer sees the end at once
    if (!closing_) {
      if (websocket_) AppendWebSocketClose(&to_viewer_.raw(), code, reason);
      closing_ = true;
      close_sent_at_ = Clock::now();
    }
  }

  void ReadViewer(std::vector<char>& buffer) {
    for (int round = 0; round < 16 && !finished_; ++round) {
      const long n = viewer_.Read(buffer.data(), buffer.size());
      if (n == ByteStream::kWouldBlock) return;
      if (n <= 0) {
        viewer_eof_ = true;
        End(RelayEnd::kViewerClosed, n == 0 ? "viewer hung up" : "viewer connection broke");
        return;
      }
      last_from_viewer_ = Clock::now();
      ping_sent_ = false;
      FromViewer(buffer.data(), static_cast<size_t>(n));
      if (to_server_.size() >= kMaxToServer) return;
    }
  }

  void FromViewer(const char* data, size_t size) {
    if (!websocket_) {
      ToServer(data, size);
      return;
    }
    decoded_.clear();
    events_.clear();
    const bool ok =
        decoder_.Feed(reinterpret_cast<const uint8_t*>(data), size, &decoded_, &events_);
    if (!decoded_.empty()) ToServer(decoded_.data(), decoded_.size());
    for (const auto& e : events_) {
      if (closing_) break;  // after our close frame only theirs matters (decoder_.closed())
      if (e.type == WebSocketDecoder::EventType::kPing) {
        AppendWebSocketFrame(&to_viewer_.raw(), kWsPong, e.payload);
      } else if (e.type == WebSocketDecoder::EventType::kClose) {
        Close(kWsCloseNormal, "", RelayEnd::kViewerClosed);
      }
    }
    if (!ok && !closing_) {
      if (counters_) ++counters_->websocket_errors;
      Close(decoder_.close_code(), decoder_.why(), RelayEnd::kProtocolError);
    }
  }

  void ToServer(const char* data, size_t size) {
    if (closing_ || finished_ || size == 0) return;
    from_viewer_bytes_ += size;
    if (counters_) counters_->bytes_from_viewers += static_cast<long long>(size);
    to_server_.Append(std::string_view(data, size));
    if (!checked_rfb_ && to_server_.size() >= 4) {
      checked_rfb_ = true;
      const std::string first4(to_server_.front(), 4);
      if (first4 != "RFB ") {
        if (counters_) ++counters_->not_rfb;
        to_server_ = ByteQueue();  // not one byte of it goes on
        if (!websocket_ && LooksLikeHttp(first4)) {
          to_viewer_.Append(NativePortHttpAnswer());
          Close(0, "an HTTP request on the native VNC port", RelayEnd::kNotRfb);
          return;
        }
        Close(kWsCloseProtocolError, "not an RFB client", RelayEnd::kNotRfb);
        return;
      }
    }
    if (!server_spoke_ && to_server_.size() > kMaxBeforeServer)
      Close(kWsClosePolicyViolation, "too much data before the server spoke", RelayEnd::kNotRfb);
  }

  void ReadServer(std::vector<char>& buffer) {
    for (int round = 0; round < 16 && to_viewer_.size() < kMaxToViewer; ++round) {
      const ssize_t n = recv(vnc_.get(), buffer.data(), buffer.size(), MSG_DONTWAIT);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
      if (n <= 0) {
        server_eof_ = true;
        // LibVNCServer closed (wrong password, refused, shutdown): flush what it said, then end
        Close(kWsCloseNormal, "the VNC session ended", RelayEnd::kServerClosed);
        return;
      }
      server_bytes_ += static_cast<size_t>(n);
      if (server_bytes_ >= kRfbVersionBytes) server_spoke_ = true;
      to_viewer_bytes_ += static_cast<uint64_t>(n);
      if (counters_) counters_->bytes_to_viewers += n;
      const std::string_view chunk(buffer.data(), static_cast<size_t>(n));
      if (websocket_) {
        AppendWebSocketFrame(&to_viewer_.raw(), kWsBinary, chunk);
      } else {
        to_viewer_.Append(chunk);
      }
    }
  }

  void WriteViewer() {
    while (!to_viewer_.empty()) {
      const long n = viewer_.Write(to_viewer_.front(), to_viewer_.size());
      if (n == ByteStream::kWouldBlock) return;
      if (n <= 0) {
        End(RelayEnd::kViewerClosed, "viewer connection broke");
        return;
      }
      to_viewer_.Consume(static_cast<size_t>(n));
      last_write_progress_ = Clock::now();
    }
  }

  void WriteServer() {
    while (!to_server_.empty()) {
      const ssize_t n =
          send(vnc_.get(), to_server_.front(), to_server_.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
      if (n <= 0) {
        server_eof_ = true;
        Close(kWsCloseNormal, "the VNC session ended", RelayEnd::kServerClosed);
        return;
      }
      to_server_.Consume(static_cast<size_t>(n));
    }
  }

  void CheckTimers() {
    const auto now = Clock::now();
    if (closing_ && now - close_sent_at_ > milliseconds(kCloseLingerMs)) {
      End(RelayEnd::kTimeout, "the viewer did not finish closing");
      return;
    }
    if (!to_viewer_.empty() && now - last_write_progress_ > milliseconds(limits_.write_stall_ms)) {
      End(RelayEnd::kTimeout, "the viewer stopped reading");
      return;
    }
    if (!websocket_ || closing_) return;
    const auto silent = now - last_from_viewer_;
    if (silent > milliseconds(limits_.ws_dead_ms)) {
      End(RelayEnd::kTimeout, "no answer to pings");
      return;
    }
    if (silent > milliseconds(limits_.ws_ping_interval_ms) && !ping_sent_) {
      AppendWebSocketFrame(&to_viewer_.raw(), kWsPing, "qscope");
      ping_sent_ = true;
    }
  }

  ByteStream& viewer_;
  const bool websocket_;
  UniqueFd vnc_;
  RelayLimits limits_;
  const std::atomic<bool>& stop_;
  RelayCounters* counters_;
  WebSocketDecoder decoder_;
  std::string decoded_;
  std::vector<WebSocketDecoder::Event> events_;
  ByteQueue to_viewer_, to_server_;
  bool server_spoke_ = false, checked_rfb_ = false;
  size_t server_bytes_ = 0;
  bool viewer_eof_ = false, server_eof_ = false;
  bool closing_ = false, finished_ = false, ended_ = false, ping_sent_ = false;
  Clock::time_point last_from_viewer_, last_write_progress_, close_sent_at_;
  uint64_t to_viewer_bytes_ = 0, from_viewer_bytes_ = 0;
  RelayOutcome outcome_;
};

}  // namespace

std::string NativePortHttpAnswer() {
  const std::string body =
      "This is the native VNC port of qscope serve (for VNC viewers). Browsers open the web "
      "address that qscope serve printed.\n";
  return "HTTP/1.1 400 Bad Request\r\nContent-Type: text/plain; charset=utf-8\r\nContent-Length: " +
         std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n" + body;
}

RelayOutcome RunViewerRelay(ByteStream& viewer, ViewerFraming framing, std::string initial,
                            UniqueFd vnc, const RelayLimits& limits, const std::atomic<bool>& stop,
                            RelayCounters* counters) {
  Relay relay(viewer, framing, std::move(vnc), limits, stop, counters);
  return relay.Run(initial);
}

void RefuseViewer(ByteStream& viewer, ViewerFraming framing, std::string initial,
                  const std::string& reason, int timeout_ms, const std::atomic<bool>& stop) {
  const bool websocket = framing == ViewerFraming::kWebSocket;
  const Deadline deadline = Clock::now() + milliseconds(timeout_ms);
  auto frame = [&](std::string_view payload) {
    if (!websocket) return std::string(payload);
    std::string out;
    AppendWebSocketFrame(&out, kWsBinary, payload);
    return out;
  };
  auto finish = [&] {
    if (websocket) {
      std::string close;
      AppendWebSocketClose(&close, kWsCloseTryAgainLater, reason);
      WriteAll(viewer, close, deadline, stop);
    }
    viewer.CloseNotify();
  };
  if (!WriteAll(viewer, frame("RFB 003.008\n"), deadline, stop)) return;
  // the viewer's version decides the form of the failure (3.3: a u32 security type)
  WebSocketDecoder decoder;
  std::string version;
  std::vector<WebSocketDecoder::Event> events;
  char buffer[4096];
  std::string pending = std::move(initial);
  while (version.size() < kRfbVersionBytes) {
    if (pending.empty()) {
      const long n = ReadSome(viewer, buffer, sizeof buffer, deadline, stop);
      if (n <= 0) return finish();
      pending.assign(buffer, static_cast<size_t>(n));
    }
    if (websocket) {
      if (!decoder.Feed(reinterpret_cast<const uint8_t*>(pending.data()), pending.size(), &version,
                        &events) ||
          decoder.closed()) {
        return finish();
      }
    } else {
      version += pending;
    }
    pending.clear();
  }
  const bool v33 = version.compare(0, kRfbVersionBytes, "RFB 003.003\n") == 0;
  std::string failure;
  auto put32 = [&](uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) failure.push_back(static_cast<char>(v >> shift));
  };
  if (v33) {
    put32(0);  // security type "invalid"
  } else {
    failure.push_back('\0');  // no security types
  }
  put32(static_cast<uint32_t>(reason.size()));
  failure += reason;
  WriteAll(viewer, frame(failure), deadline, stop);
  finish();
}

}  // namespace qscope::serve
