// A minimal static file server for the noVNC client: GET/HEAD of regular files under one root
// directory, one short-lived thread per connection, "Connection: close", no directory listings,
// no paths outside the root. LibVNCServer's own HTTP server is broken in 0.9.14 (see design.md).
#pragma once

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace qscope::serve {

class StaticHttpServer {
 public:
  // Binds `address`:`port` (0 = any free port). `redirect_root`, when not empty, is where a GET of
  // "/" is redirected (the full noVNC URL). Throws std::runtime_error naming the address.
  StaticHttpServer(const std::string& root, const std::string& address, int port,
                   std::string redirect_root = "");
  ~StaticHttpServer();  // stops accepting and waits (bounded) for open connections
  StaticHttpServer(const StaticHttpServer&) = delete;
  StaticHttpServer& operator=(const StaticHttpServer&) = delete;

  int port() const { return port_; }
  long requests_served() const { return requests_.load(); }
  void set_redirect_root(const std::string& url);

 private:
  void AcceptLoop();
  void Serve(int fd);

  std::string root_;
  std::string redirect_root_;
  std::mutex redirect_mutex_;
  int listen_fd_ = -1;
  int wake_pipe_[2] = {-1, -1};
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<long> requests_{0};
  std::mutex conn_mutex_;
  std::condition_variable conn_cv_;
  int open_connections_ = 0;
  std::thread accept_thread_;
};

}  // namespace qscope::serve
