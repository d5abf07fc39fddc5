// A client connection as the fronts see it: a non-blocking byte stream over a socket, plain or
// TLS (GnuTLS). Also the TLS credentials (certificate and key) and the handful of blocking
// helpers with deadlines that the request reader and the refusals use.
#pragma once

#include <gnutls/gnutls.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <string>

namespace qscope::serve {

using Deadline = std::chrono::steady_clock::time_point;

class ByteStream {
 public:
  static constexpr long kWouldBlock = -1;  // nothing now; poll and try again
  static constexpr long kFailed = -2;      // the connection is broken

  explicit ByteStream(int fd) : fd_(fd) {}  // `fd` stays owned by the caller
  virtual ~ByteStream() = default;
  ByteStream(const ByteStream&) = delete;
  ByteStream& operator=(const ByteStream&) = delete;

  // Non-blocking. Bytes moved (> 0), 0 at the end of the stream, kWouldBlock or kFailed.
  virtual long Read(char* buffer, size_t size);
  virtual long Write(const char* data, size_t size);
  // True when Read can return bytes without the socket being readable (TLS buffers records).
  virtual bool Buffered() const { return false; }
  // True when the last Read that would block is waiting for the socket to become writable.
  virtual bool ReadWantsWrite() const { return false; }
  // Ends the stream politely where the protocol has a way (TLS close_notify); best effort.
  virtual void CloseNotify() {}

  int fd() const { return fd_; }
  bool tls() const { return tls_; }

 protected:
  int fd_;
  bool tls_ = false;
};

// A certificate chain and its private key, loaded once and shared by every TLS session.
class TlsCredentials {
 public:
  // Reads both PEM files (regular files, at most 1 MiB). Throws ServeOptionError naming
  // --tls-cert or --tls-key and saying what GnuTLS found wrong (or a key/certificate mismatch).
  TlsCredentials(const std::string& cert_file, const std::string& key_file);
  ~TlsCredentials();
  TlsCredentials(const TlsCredentials&) = delete;
  TlsCredentials& operator=(const TlsCredentials&) = delete;
  gnutls_certificate_credentials_t get() const { return credentials_; }

 private:
  gnutls_certificate_credentials_t credentials_ = nullptr;
};

// A server-side TLS session over a connected socket.
class TlsStream : public ByteStream {
 public:
  // Runs the handshake until `deadline`. Null (and *error says why) when it fails.
  static std::unique_ptr<TlsStream> Accept(int fd, const TlsCredentials& credentials,
                                           Deadline deadline, const std::atomic<bool>& stop,
                                           std::string* error);
  ~TlsStream() override;

  long Read(char* buffer, size_t size) override;
  long Write(const char* data, size_t size) override;
  bool Buffered() const override;
  bool ReadWantsWrite() const override { return read_wants_write_; }
  void CloseNotify() override;

 private:
  TlsStream(int fd, gnutls_session_t session);
  gnutls_session_t session_;
  size_t pending_write_ = 0;  // size of a record send that would block (to be resumed)
  bool read_wants_write_ = false;
};

// Waits for `fd` to be ready for `events` (POLLIN/POLLOUT) until `deadline` or `stop`.
// False on timeout, stop or error.
bool WaitReady(int fd, short events, Deadline deadline, const std::atomic<bool>& stop);
// Reads some bytes before `deadline`: > 0 bytes, 0 at the end, kFailed on error or timeout.
long ReadSome(ByteStream& stream, char* buffer, size_t size, Deadline deadline,
              const std::atomic<bool>& stop);
// Writes everything before `deadline`; false when that fails.
bool WriteAll(ByteStream& stream, const char* data, size_t size, Deadline deadline,
              const std::atomic<bool>& stop);
inline bool WriteAll(ByteStream& stream, const std::string& data, Deadline deadline,
                     const std::atomic<bool>& stop) {
  return WriteAll(stream, data.data(), data.size(), deadline, stop);
}

}  // namespace qscope::serve
