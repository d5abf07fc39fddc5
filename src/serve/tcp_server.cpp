#include "serve/tcp_server.h"

#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>

#include <cerrno>
#include <system_error>

#include "serve/tcp_listen.h"

namespace qscope::serve {

void TcpConnection::SetWaiting(bool waiting) {
  std::lock_guard<std::mutex> lock(*mutex_);
  waiting_ = waiting;
  if (waiting) waiting_since_ = std::chrono::steady_clock::now();
}

TcpServer::TcpServer(const std::string& label, const std::string& address, int port,
                     int max_connections, Handler handler, Refuser refuse)
    : label_(label),
      max_connections_(max_connections),
      handler_(std::move(handler)),
      refuse_(std::move(refuse)) {
  listen_fd_.Reset(ListenTcp(address, port, 64, label, "cannot listen"));
  sockaddr_storage bound{};
  socklen_t len = sizeof bound;
  getsockname(listen_fd_.get(), reinterpret_cast<sockaddr*>(&bound), &len);
  port_ = bound.ss_family == AF_INET6 ? ntohs(reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port)
                                      : ntohs(reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
}

TcpServer::~TcpServer() { Shutdown(); }

void TcpServer::Start() {
  if (!accept_thread_.joinable() && !stop_) accept_thread_ = std::thread([this] { AcceptLoop(); });
}

void TcpServer::Shutdown() {
  stop_ = true;
  wake_.Wake();
  if (accept_thread_.joinable()) accept_thread_.join();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& c : connections_) shutdown(c->fd(), SHUT_RDWR);
  }
  Reap(true);
}

int TcpServer::connections() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(connections_.size());
}

void TcpServer::Reap(bool all) {
  std::list<std::unique_ptr<TcpConnection>> finished;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = connections_.begin(); it != connections_.end();) {
      if (all || (*it)->done_) {
        finished.push_back(std::move(*it));
        it = connections_.erase(it);
      } else {
        ++it;
      }
    }
  }
  for (auto& c : finished) {
    if (c->thread_.joinable()) c->thread_.join();
  }
}

void TcpServer::AcceptLoop() {
  while (!stop_) {
    pollfd fds[2] = {{listen_fd_.get(), POLLIN, 0}, {wake_.read_fd(), POLLIN, 0}};
    // wake now and then to join finished connection threads
    if (poll(fds, 2, 1000) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    Reap(false);
    if (stop_ || (fds[1].revents & POLLIN)) break;
    if (!(fds[0].revents & POLLIN)) continue;
    sockaddr_storage addr{};
    socklen_t addr_len = sizeof addr;
    UniqueFd fd(accept4(listen_fd_.get(), reinterpret_cast<sockaddr*>(&addr), &addr_len,
                        SOCK_CLOEXEC | SOCK_NONBLOCK));
    if (!fd) continue;
    ++accepted_;
    const int one = 1;
    setsockopt(fd.get(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    // dead peers (a laptop closed mid-session) are noticed within ~2 minutes
    setsockopt(fd.get(), SOL_SOCKET, SO_KEEPALIVE, &one, sizeof one);
    const int idle = 60, interval = 10, count = 6;
    setsockopt(fd.get(), IPPROTO_TCP, TCP_KEEPIDLE, &idle, sizeof idle);
    setsockopt(fd.get(), IPPROTO_TCP, TCP_KEEPINTVL, &interval, sizeof interval);
    setsockopt(fd.get(), IPPROTO_TCP, TCP_KEEPCNT, &count, sizeof count);
    char host[NI_MAXHOST] = "?";
    getnameinfo(reinterpret_cast<sockaddr*>(&addr), addr_len, host, sizeof host, nullptr, 0,
                NI_NUMERICHOST);

    auto conn = std::make_unique<TcpConnection>();
    conn->fd_ = std::move(fd);
    conn->peer_ = host;
    conn->mutex_ = &mutex_;
    conn->stop_ = &stop_;
    TcpConnection* raw = conn.get();
    bool refuse = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      int live = 0;
      TcpConnection* oldest = nullptr;
      for (auto& c : connections_) {
        if (c->dropped_ || c->done_) continue;
        ++live;
        if (c->waiting_ && (!oldest || c->waiting_since_ < oldest->waiting_since_))
          oldest = c.get();
      }
      if (live >= max_connections_) {
        if (oldest) {
          oldest->dropped_ = true;
          shutdown(oldest->fd(), SHUT_RDWR);  // its thread sees the end and finishes
          ++dropped_;
        } else {
          refuse = true;
        }
      }
      // connections dropped but not yet finished still hold a thread: bound those too
      if (!refuse && static_cast<int>(connections_.size()) >= 2 * max_connections_) refuse = true;
      if (!refuse) connections_.push_back(std::move(conn));
    }
    if (refuse) {
      ++refused_;
      if (refuse_) refuse_(raw->fd());
      continue;  // `conn` closes the socket
    }
    try {
      raw->thread_ = std::thread([this, raw] {
        handler_(*raw);
        // the peer sees the end now; the descriptor itself is closed when the thread is joined
        // (another thread may still call shutdown on it until then)
        shutdown(raw->fd(), SHUT_RDWR);
        raw->done_ = true;
      });
    } catch (const std::system_error&) {
      ++refused_;
      if (refuse_) refuse_(raw->fd());
      raw->done_ = true;
    }
  }
}

}  // namespace qscope::serve
