#include "serve/byte_stream.h"

#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>

#include "serve/serve_options.h"

namespace qscope::serve {

long ByteStream::Read(char* buffer, size_t size) {
  for (;;) {
    const ssize_t n = recv(fd_, buffer, size, 0);
    if (n >= 0) return static_cast<long>(n);
    if (errno == EINTR) continue;
    return errno == EAGAIN || errno == EWOULDBLOCK ? kWouldBlock : kFailed;
  }
}

long ByteStream::Write(const char* data, size_t size) {
  for (;;) {
    const ssize_t n = send(fd_, data, size, MSG_NOSIGNAL);
    if (n >= 0) return static_cast<long>(n);
    if (errno == EINTR) continue;
    return errno == EAGAIN || errno == EWOULDBLOCK ? kWouldBlock : kFailed;
  }
}

// ---- TLS -------------------------------------------------------------------------------------

TlsCredentials::TlsCredentials(const std::string& cert_file, const std::string& key_file) {
  const std::string cert = ReadSmallFile("--tls-cert", cert_file, 1 << 20, "certificate file");
  const std::string key = ReadSmallFile("--tls-key", key_file, 1 << 20, "key file");
  if (gnutls_certificate_allocate_credentials(&credentials_) != GNUTLS_E_SUCCESS) {
    credentials_ = nullptr;
    throw std::runtime_error("GnuTLS: cannot allocate credentials");
  }
  gnutls_datum_t cert_datum{reinterpret_cast<unsigned char*>(const_cast<char*>(cert.data())),
                            static_cast<unsigned>(cert.size())};
  gnutls_datum_t key_datum{reinterpret_cast<unsigned char*>(const_cast<char*>(key.data())),
                           static_cast<unsigned>(key.size())};
  const int r = gnutls_certificate_set_x509_key_mem(credentials_, &cert_datum, &key_datum,
                                                    GNUTLS_X509_FMT_PEM);
  if (r < 0) {
    gnutls_certificate_free_credentials(credentials_);
    credentials_ = nullptr;
    // name the file GnuTLS most likely objects to
    const bool key_problem = r == GNUTLS_E_CERTIFICATE_KEY_MISMATCH ||
                             r == GNUTLS_E_DECRYPTION_FAILED || r == GNUTLS_E_PK_INVALID_PRIVKEY ||
                             key.find("PRIVATE KEY-----") == std::string::npos;
    const bool cert_problem = cert.find("-----BEGIN CERTIFICATE-----") == std::string::npos;
    const std::string why = std::string("TLS: ") + gnutls_strerror(r);
    if (cert_problem && r != GNUTLS_E_CERTIFICATE_KEY_MISMATCH)
      throw ServeOptionError("--tls-cert", cert_file, why);
    if (key_problem) throw ServeOptionError("--tls-key", key_file, why);
    throw ServeOptionError("--tls-cert", cert_file, why);
  }
}

TlsCredentials::~TlsCredentials() {
  if (credentials_) gnutls_certificate_free_credentials(credentials_);
}

TlsStream::TlsStream(int fd, gnutls_session_t session) : ByteStream(fd), session_(session) {
  tls_ = true;
}

TlsStream::~TlsStream() { gnutls_deinit(session_); }

std::unique_ptr<TlsStream> TlsStream::Accept(int fd, const TlsCredentials& credentials,
                                             Deadline deadline, const std::atomic<bool>& stop,
                                             std::string* error) {
  gnutls_session_t session = nullptr;
  if (gnutls_init(&session, GNUTLS_SERVER | GNUTLS_NONBLOCK | GNUTLS_NO_SIGNAL) != 0) {
    *error = "cannot start a TLS session";
    return nullptr;
  }
  std::unique_ptr<TlsStream> stream(new TlsStream(fd, session));
  if (gnutls_set_default_priority(session) != 0 ||
      gnutls_credentials_set(session, GNUTLS_CRD_CERTIFICATE, credentials.get()) != 0) {
    *error = "cannot set up the TLS session";
    return nullptr;
  }
  gnutls_certificate_server_set_request(session, GNUTLS_CERT_IGNORE);
  gnutls_transport_set_int(session, fd);
  for (;;) {
    const int r = gnutls_handshake(session);
    if (r == GNUTLS_E_SUCCESS) return stream;
    if (r == GNUTLS_E_AGAIN || r == GNUTLS_E_INTERRUPTED || !gnutls_error_is_fatal(r)) {
      const short events = gnutls_record_get_direction(session) ? POLLOUT : POLLIN;
      if (!WaitReady(fd, events, deadline, stop)) {
        *error = "TLS handshake timed out";
        return nullptr;
      }
      continue;
    }
    *error = std::string("TLS handshake failed: ") + gnutls_strerror(r);
    return nullptr;
  }
}

long TlsStream::Read(char* buffer, size_t size) {
  read_wants_write_ = false;
  for (;;) {
    const ssize_t r = gnutls_record_recv(session_, buffer, size);
    if (r >= 0) return static_cast<long>(r);
    if (r == GNUTLS_E_INTERRUPTED) continue;
    if (r == GNUTLS_E_AGAIN) {
      read_wants_write_ = gnutls_record_get_direction(session_) == 1;
      return kWouldBlock;
    }
    if (r == GNUTLS_E_PREMATURE_TERMINATION) return 0;
    if (!gnutls_error_is_fatal(static_cast<int>(r))) continue;  // a warning alert
    return kFailed;
  }
}

long TlsStream::Write(const char* data, size_t size) {
  for (;;) {
    // a send that would block must be resumed with (nullptr, 0) and then reports its full size
    const ssize_t r = pending_write_
                          ? gnutls_record_send(session_, nullptr, 0)
                          : gnutls_record_send(session_, data, std::min<size_t>(size, 16384));
    if (r >= 0) {
      pending_write_ = 0;
      return static_cast<long>(r);
    }
    if (r == GNUTLS_E_INTERRUPTED) continue;
    if (r == GNUTLS_E_AGAIN) {
      if (!pending_write_) pending_write_ = std::min<size_t>(size, 16384);
      return kWouldBlock;
    }
    return kFailed;
  }
}

bool TlsStream::Buffered() const { return gnutls_record_check_pending(session_) > 0; }

void TlsStream::CloseNotify() { gnutls_bye(session_, GNUTLS_SHUT_WR); }

// ---- blocking helpers ------------------------------------------------------------------------

bool WaitReady(int fd, short events, Deadline deadline, const std::atomic<bool>& stop) {
  for (;;) {
    if (stop) return false;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) return false;
    pollfd p{fd, events, 0};
    const int r = poll(&p, 1, static_cast<int>(std::min<long>(left, 250)));
    if (r < 0 && errno != EINTR) return false;
    if (r > 0) return !(p.revents & POLLNVAL);  // POLLHUP/POLLERR: the next call sees the error
  }
}

long ReadSome(ByteStream& stream, char* buffer, size_t size, Deadline deadline,
              const std::atomic<bool>& stop) {
  for (;;) {
    const long n = stream.Read(buffer, size);
    if (n != ByteStream::kWouldBlock) return n;
    if (!WaitReady(stream.fd(), stream.ReadWantsWrite() ? POLLOUT : POLLIN, deadline, stop))
      return ByteStream::kFailed;
  }
}

bool WriteAll(ByteStream& stream, const char* data, size_t size, Deadline deadline,
              const std::atomic<bool>& stop) {
  while (size > 0) {
    const long n = stream.Write(data, size);
    if (n == ByteStream::kFailed || n == 0) return false;
    if (n == ByteStream::kWouldBlock) {
      if (!WaitReady(stream.fd(), POLLOUT, deadline, stop)) return false;
      continue;
    }
    data += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

}  // namespace qscope::serve
