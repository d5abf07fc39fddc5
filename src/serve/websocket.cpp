#include "serve/websocket.h"

#include <gnutls/crypto.h>

#include <algorithm>
#include <cstring>

namespace qscope::serve {
namespace {

constexpr char kWebSocketGuid[] = "258EAFA5-E914-47DA-95CA-C5AB0DC85B11";
constexpr char kBase64Alphabet[] =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

bool IsBase64Char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '+' ||
         c == '/';
}

// Close codes a peer may send (RFC 6455 7.4.1-7.4.2): 1004-1006 and 1015 are reserved.
bool IsValidCloseCode(uint16_t code) {
  if (code >= 3000 && code <= 4999) return true;
  return (code >= 1000 && code <= 1003) || (code >= 1007 && code <= 1014);
}

}  // namespace

std::string Base64Encode(const uint8_t* data, size_t size) {
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (size_t i = 0; i < size; i += 3) {
    const uint32_t b0 = data[i], b1 = i + 1 < size ? data[i + 1] : 0,
                   b2 = i + 2 < size ? data[i + 2] : 0;
    const uint32_t triple = b0 << 16 | b1 << 8 | b2;
    out.push_back(kBase64Alphabet[(triple >> 18) & 63]);
    out.push_back(kBase64Alphabet[(triple >> 12) & 63]);
    out.push_back(i + 1 < size ? kBase64Alphabet[(triple >> 6) & 63] : '=');
    out.push_back(i + 2 < size ? kBase64Alphabet[triple & 63] : '=');
  }
  return out;
}

std::string WebSocketAcceptKey(std::string_view client_key) {
  std::string text(client_key);
  text += kWebSocketGuid;
  uint8_t digest[20];
  gnutls_hash_fast(GNUTLS_DIG_SHA1, text.data(), text.size(), digest);
  return Base64Encode(digest, sizeof digest);
}

bool IsValidWebSocketKey(std::string_view key) {
  // 16 bytes -> 22 significant characters and "==", the last one holding only 4 bits
  if (key.size() != 24 || key[22] != '=' || key[23] != '=') return false;
  for (size_t i = 0; i < 22; ++i) {
    if (!IsBase64Char(key[i])) return false;
  }
  const char* last = std::strchr(kBase64Alphabet, key[21]);
  return ((last - kBase64Alphabet) & 15) == 0;
}

bool IsValidUtf8(std::string_view s) {
  size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    int extra;
    uint32_t cp;
    if ((c & 0xE0) == 0xC0) {
      extra = 1;
      cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      extra = 2;
      cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      extra = 3;
      cp = c & 0x07;
    } else {
      return false;
    }
    if (i + static_cast<size_t>(extra) >= s.size()) return false;
    for (int k = 1; k <= extra; ++k) {
      const auto cc = static_cast<unsigned char>(s[i + k]);
      if ((cc & 0xC0) != 0x80) return false;
      cp = cp << 6 | (cc & 0x3F);
    }
    static const uint32_t kMin[4] = {0, 0x80, 0x800, 0x10000};
    if (cp < kMin[extra] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += static_cast<size_t>(extra) + 1;
  }
  return true;
}

bool WebSocketDecoder::Fail(uint16_t code, const char* why) {
  close_code_ = code;
  why_ = why;
  return false;
}

bool WebSocketDecoder::StartFrame() {
  const uint8_t b0 = header_[0], b1 = header_[1];
  fin_ = b0 & 0x80;
  opcode_ = b0 & 0x0F;
  if (b0 & 0x70) return Fail(kWsCloseProtocolError, "reserved bits set (no extension agreed)");
  const uint8_t len7 = b1 & 0x7F;
  uint64_t size = len7;
  size_t at = 2;
  if (len7 == 126) {
    size = static_cast<uint64_t>(header_[2]) << 8 | header_[3];
    if (size < 126) return Fail(kWsCloseProtocolError, "length not in its shortest form");
    at = 4;
  } else if (len7 == 127) {
    size = 0;
    for (int i = 0; i < 8; ++i) size = size << 8 | header_[2 + i];
    if (size >> 63) return Fail(kWsCloseProtocolError, "length with its top bit set");
    if (size <= 0xFFFF) return Fail(kWsCloseProtocolError, "length not in its shortest form");
    at = 10;
  }
  std::memcpy(mask_, header_ + at, 4);
  payload_size_ = size;
  payload_done_ = 0;
  ++frames_;
  switch (opcode_) {
    case kWsClose:
    case kWsPing:
    case kWsPong:
      if (!fin_) return Fail(kWsCloseProtocolError, "fragmented control frame");
      if (size > 125) return Fail(kWsCloseProtocolError, "control frame longer than 125 bytes");
      control_.clear();
      return true;
    case kWsText:
      return Fail(kWsCloseUnsupportedData, "text messages are not accepted (RFB is binary)");
    case kWsBinary:
      if (in_message_) return Fail(kWsCloseProtocolError, "new message inside a fragmented one");
      in_message_ = true;
      message_bytes_ = 0;
      break;
    case kWsContinuation:
      if (!in_message_) return Fail(kWsCloseProtocolError, "continuation without a message");
      break;
    default:
      return Fail(kWsCloseProtocolError, "unknown opcode");
  }
  if (size > limits_.max_frame_payload) return Fail(kWsCloseMessageTooBig, "frame too large");
  if (message_bytes_ + size > limits_.max_message_bytes)
    return Fail(kWsCloseMessageTooBig, "message too large");
  message_bytes_ += size;
  return true;
}

bool WebSocketDecoder::FinishFrame(std::vector<Event>* events) {
  in_payload_ = false;
  header_have_ = 0;
  if (opcode_ == kWsBinary || opcode_ == kWsContinuation) {
    if (fin_) in_message_ = false;
    return true;
  }
  Event e;
  e.payload = control_;
  if (opcode_ == kWsPing) {
    e.type = EventType::kPing;
  } else if (opcode_ == kWsPong) {
    e.type = EventType::kPong;
  } else {
    e.type = EventType::kClose;
    if (control_.size() == 1) return Fail(kWsCloseProtocolError, "close frame of one byte");
    if (control_.empty()) {
      e.close_code = 1005;  // "no status received"
    } else {
      e.close_code = static_cast<uint16_t>(static_cast<uint8_t>(control_[0]) << 8 |
                                           static_cast<uint8_t>(control_[1]));
      if (!IsValidCloseCode(e.close_code)) return Fail(kWsCloseProtocolError, "invalid close code");
      e.close_reason = control_.substr(2);
      if (!IsValidUtf8(e.close_reason))
        return Fail(kWsCloseInvalidPayload, "close reason not UTF-8");
    }
    closed_ = true;
  }
  events->push_back(std::move(e));
  return true;
}

bool WebSocketDecoder::Feed(const uint8_t* bytes, size_t size, std::string* data,
                            std::vector<Event>* events) {
  if (failed()) return false;
  size_t i = 0;
  while (i < size && !closed_) {
    if (!in_payload_) {
      header_[header_have_++] = bytes[i++];
      if (header_have_ == 2 && !(header_[1] & 0x80))
        return Fail(kWsCloseProtocolError, "client frame not masked");
      if (header_have_ < 2) continue;
      const uint8_t len7 = header_[1] & 0x7F;
      const size_t need = 2 + (len7 == 126 ? 2 : len7 == 127 ? 8 : 0) + 4;
      if (header_have_ < need) continue;
      if (!StartFrame()) return false;
      in_payload_ = true;
      if (payload_size_ == 0 && !FinishFrame(events)) return false;
      continue;
    }
    const size_t take = static_cast<size_t>(
        std::min<uint64_t>(payload_size_ - payload_done_, static_cast<uint64_t>(size - i)));
    const bool control = opcode_ & 0x08;
    std::string* out = control ? &control_ : data;
    const size_t start = out->size();
    out->append(reinterpret_cast<const char*>(bytes + i), take);
    char* p = out->data() + start;
    for (size_t k = 0; k < take; ++k)
      p[k] = static_cast<char>(p[k] ^ mask_[(payload_done_ + k) & 3]);
    payload_done_ += take;
    i += take;
    if (payload_done_ == payload_size_ && !FinishFrame(events)) return false;
  }
  return true;
}

void AppendWebSocketFrame(std::string* out, uint8_t opcode, std::string_view payload, bool fin) {
  out->push_back(static_cast<char>((fin ? 0x80 : 0) | (opcode & 0x0F)));
  const uint64_t n = payload.size();
  if (n <= 125) {
    out->push_back(static_cast<char>(n));
  } else if (n <= 0xFFFF) {
    out->push_back(126);
    out->push_back(static_cast<char>(n >> 8));
    out->push_back(static_cast<char>(n & 0xFF));
  } else {
    out->push_back(127);
    for (int shift = 56; shift >= 0; shift -= 8) out->push_back(static_cast<char>(n >> shift));
  }
  out->append(payload);
}

void AppendWebSocketClose(std::string* out, uint16_t code, std::string_view reason) {
  if (reason.size() > 123) {
    size_t cut = 123;
    // do not split a UTF-8 sequence: back up over continuation bytes
    while (cut > 0 && (static_cast<unsigned char>(reason[cut]) & 0xC0) == 0x80) --cut;
    reason = reason.substr(0, cut);
  }
  std::string payload;
  payload.push_back(static_cast<char>(code >> 8));
  payload.push_back(static_cast<char>(code & 0xFF));
  payload.append(reason);
  AppendWebSocketFrame(out, kWsClose, payload);
}

}  // namespace qscope::serve
