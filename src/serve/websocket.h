// The WebSocket protocol (RFC 6455) as the web front speaks it: the opening handshake's key,
// an incremental decoder of client frames and the encoder of server frames. Pure code, no
// sockets (unit-tested and fuzzed). The front carries a byte stream (RFB) over binary messages:
//   - client frames must be masked, have no reserved bits (no extensions are negotiated) and use
//     the shortest length encoding; text messages are refused (RFB is binary);
//   - control frames (close, ping, pong) are at most 125 bytes and never fragmented, and may come
//     between the fragments of a message; a close frame's code and UTF-8 reason are checked;
//   - one frame and one message carry at most WebSocketLimits bytes.
// Data is streamed: payload bytes are handed on as they arrive, never buffered per message.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace qscope::serve {

// Close codes (RFC 6455 section 7.4.1).
enum WebSocketCloseCode : uint16_t {
  kWsCloseNormal = 1000,
  kWsCloseGoingAway = 1001,
  kWsCloseProtocolError = 1002,
  kWsCloseUnsupportedData = 1003,
  kWsCloseInvalidPayload = 1007,
  kWsClosePolicyViolation = 1008,
  kWsCloseMessageTooBig = 1009,
  kWsCloseInternalError = 1011,
  kWsCloseTryAgainLater = 1013,
};

enum WebSocketOpcode : uint8_t {
  kWsContinuation = 0x0,
  kWsText = 0x1,
  kWsBinary = 0x2,
  kWsClose = 0x8,
  kWsPing = 0x9,
  kWsPong = 0xA,
};

// Sec-WebSocket-Accept for a client's Sec-WebSocket-Key: base64(SHA-1(key + RFC GUID)).
std::string WebSocketAcceptKey(std::string_view client_key);
// True for a Sec-WebSocket-Key the RFC allows: base64 of 16 bytes (24 characters).
bool IsValidWebSocketKey(std::string_view key);
// Strict UTF-8 (no overlong forms, no surrogates, nothing above U+10FFFF).
bool IsValidUtf8(std::string_view s);
// Standard base64 with padding.
std::string Base64Encode(const uint8_t* data, size_t size);

struct WebSocketLimits {
  size_t max_frame_payload = 1 << 20;  // bytes in one frame
  size_t max_message_bytes = 1 << 20;  // bytes in one (possibly fragmented) message
};

// Decodes the client-to-server frames of one connection, fed in arbitrary pieces.
class WebSocketDecoder {
 public:
  enum class EventType { kPing, kPong, kClose };
  struct Event {
    EventType type;
    std::string payload;      // ping/pong payload; a close frame's raw payload
    uint16_t close_code = 0;  // kClose: the code sent, 1005 (none) when the payload was empty
    std::string close_reason;
  };

  explicit WebSocketDecoder(WebSocketLimits limits = {}) : limits_(limits) {}

  // Consumes `bytes`: unmasked payload bytes of binary messages are appended to `data`, control
  // frames to `events`. Returns false at the first protocol violation; close_code() and why()
  // then say what to answer. After a violation or a close frame the rest is ignored.
  bool Feed(const uint8_t* bytes, size_t size, std::string* data, std::vector<Event>* events);

  bool failed() const { return close_code_ != 0; }
  uint16_t close_code() const { return close_code_; }  // the code to close with after a failure
  const std::string& why() const { return why_; }
  bool closed() const { return closed_; }  // a close frame arrived
  uint64_t frames() const { return frames_; }

 private:
  bool Fail(uint16_t code, const char* why);
  bool StartFrame();  // header complete: checks it; false on a violation
  bool FinishFrame(std::vector<Event>* events);

  WebSocketLimits limits_;
  // current frame header
  uint8_t header_[14] = {};
  size_t header_have_ = 0;
  bool in_payload_ = false;
  bool fin_ = false;
  uint8_t opcode_ = 0;
  uint64_t payload_size_ = 0;
  uint64_t payload_done_ = 0;
  uint8_t mask_[4] = {};
  std::string control_;  // payload of the current control frame
  // message state
  bool in_message_ = false;
  uint64_t message_bytes_ = 0;
  bool closed_ = false;
  uint16_t close_code_ = 0;
  std::string why_;
  uint64_t frames_ = 0;
};

// Appends one unmasked (server-to-client) frame.
void AppendWebSocketFrame(std::string* out, uint8_t opcode, std::string_view payload,
                          bool fin = true);
// Appends a close frame; `reason` is cut to the 123 bytes a control frame can hold, at a UTF-8
// character boundary.
void AppendWebSocketClose(std::string* out, uint16_t code, std::string_view reason);

}  // namespace qscope::serve
