// A listening TCP socket with one thread per connection, a cap on connections, and the defence
// against slow clients: a connection marks itself "waiting" while it waits for a request (its
// head not complete yet); when the cap is reached, the connection that has waited longest is
// dropped for the newcomer, so clients that open connections and send nothing (slowloris) cannot
// lock out the ones that talk. Shutdown() wakes every connection (shutdown(2)) and joins them.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "serve/unique_fd.h"

namespace qscope::serve {

class TcpConnection {
 public:
  int fd() const { return fd_.get(); }               // non-blocking, owned by the server
  const std::string& peer() const { return peer_; }  // numeric address of the client
  // Waiting for a request: may be dropped when the server is full (see above).
  void SetWaiting(bool waiting);
  const std::atomic<bool>& stopping() const { return *stop_; }

 private:
  friend class TcpServer;
  UniqueFd fd_;
  std::string peer_;
  std::thread thread_;
  std::atomic<bool> done_{false};
  bool waiting_ = false;  // guarded by the server's mutex
  bool dropped_ = false;
  std::chrono::steady_clock::time_point waiting_since_;
  std::mutex* mutex_ = nullptr;
  const std::atomic<bool>* stop_ = nullptr;
};

class TcpServer {
 public:
  using Handler = std::function<void(TcpConnection&)>;
  // Answers a connection that cannot be taken (full, or no thread); the socket closes after.
  using Refuser = std::function<void(int fd)>;

  // Binds `address`:`port` (0 = any free port) and listens; accepting starts with Start().
  // Throws std::runtime_error "<label>cannot listen on ADDRESS:PORT: reason".
  TcpServer(const std::string& label, const std::string& address, int port, int max_connections,
            Handler handler, Refuser refuse);
  ~TcpServer();  // Shutdown()
  TcpServer(const TcpServer&) = delete;
  TcpServer& operator=(const TcpServer&) = delete;

  void Start();
  // Stops accepting, wakes every connection and joins all threads. Idempotent.
  void Shutdown();

  int port() const { return port_; }
  int connections() const;
  long accepted() const { return accepted_.load(); }
  long dropped_waiting() const { return dropped_.load(); }  // waiting ones dropped when full
  long refused() const { return refused_.load(); }

 private:
  void AcceptLoop();
  void Reap(bool all);  // joins finished connection threads (all: every one)

  std::string label_;
  int max_connections_;
  Handler handler_;
  Refuser refuse_;
  UniqueFd listen_fd_;
  WakePipe wake_;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::thread accept_thread_;
  mutable std::mutex mutex_;
  std::list<std::unique_ptr<TcpConnection>> connections_;
  std::atomic<long> accepted_{0}, dropped_{0}, refused_{0};
};

}  // namespace qscope::serve
