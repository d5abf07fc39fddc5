#include "serve/static_http.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "serve/tcp_listen.h"

namespace qscope::serve {
namespace {

constexpr int kMaxConnections = 64;      // more are answered 503 and closed
constexpr int kRequestTimeoutMs = 5000;  // a silent or slow client is dropped after this
constexpr size_t kMaxRequestBytes = 16384;

const char* ContentType(const std::string& path) {
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  if (ext == "html") return "text/html; charset=utf-8";
  if (ext == "js" || ext == "mjs") return "text/javascript; charset=utf-8";  // ES modules need it
  if (ext == "css") return "text/css; charset=utf-8";
  if (ext == "svg") return "image/svg+xml";
  if (ext == "png") return "image/png";
  if (ext == "ico") return "image/x-icon";
  if (ext == "json") return "application/json";
  if (ext == "oga" || ext == "ogg") return "audio/ogg";
  if (ext == "mp3") return "audio/mpeg";
  if (ext == "woff") return "font/woff";
  if (ext == "woff2") return "font/woff2";
  if (ext == "ttf") return "font/ttf";
  return "application/octet-stream";
}

bool SendAll(int fd, const char* data, size_t size) {
  while (size > 0) {
    pollfd p{fd, POLLOUT, 0};
    if (poll(&p, 1, kRequestTimeoutMs) <= 0) return false;
    const ssize_t n = send(fd, data, size, MSG_NOSIGNAL);
    if (n <= 0) return false;
    data += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

void SendStatus(int fd, int code, const char* reason, const std::string& extra_headers = "") {
  std::ostringstream body;
  body << code << " " << reason << "\n";
  std::ostringstream head;
  head << "HTTP/1.1 " << code << " " << reason
       << "\r\nContent-Type: text/plain\r\nContent-Length: " << body.str().size()
       << "\r\nConnection: close\r\n"
       << extra_headers << "\r\n"
       << body.str();
  const std::string s = head.str();
  SendAll(fd, s.data(), s.size());
}

// "%2e" and friends: decoded so that an encoded ".." is caught as well.
bool UrlDecode(const std::string& in, std::string* out) {
  out->clear();
  for (size_t i = 0; i < in.size(); ++i) {
    if (in[i] == '%') {
      if (i + 2 >= in.size() || !isxdigit(static_cast<unsigned char>(in[i + 1])) ||
          !isxdigit(static_cast<unsigned char>(in[i + 2]))) {
        return false;
      }
      out->push_back(static_cast<char>(std::stoi(in.substr(i + 1, 2), nullptr, 16)));
      i += 2;
    } else {
      out->push_back(in[i]);
    }
  }
  return out->find('\0') == std::string::npos;
}

}  // namespace

StaticHttpServer::StaticHttpServer(const std::string& root, const std::string& address, int port,
                                   std::string redirect_root)
    : root_(root), redirect_root_(std::move(redirect_root)) {
  listen_fd_ = ListenTcp(address, port, 64, "web server: ", "cannot listen");
  sockaddr_storage bound{};
  socklen_t len = sizeof bound;
  getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&bound), &len);
  port_ = bound.ss_family == AF_INET6 ? ntohs(reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port)
                                      : ntohs(reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
  if (pipe2(wake_pipe_, O_CLOEXEC) != 0) throw std::runtime_error("web server: pipe failed");
  accept_thread_ = std::thread([this] { AcceptLoop(); });
}

StaticHttpServer::~StaticHttpServer() {
  stop_ = true;
  if (wake_pipe_[1] >= 0) (void)!write(wake_pipe_[1], "x", 1);
  if (accept_thread_.joinable()) accept_thread_.join();
  {
    std::unique_lock<std::mutex> lock(conn_mutex_);
    conn_cv_.wait_for(lock, std::chrono::milliseconds(kRequestTimeoutMs + 1000),
                      [&] { return open_connections_ == 0; });
  }
  if (listen_fd_ >= 0) close(listen_fd_);
  for (int fd : wake_pipe_) {
    if (fd >= 0) close(fd);
  }
}

void StaticHttpServer::set_redirect_root(const std::string& url) {
  std::lock_guard<std::mutex> lock(redirect_mutex_);
  redirect_root_ = url;
}

void StaticHttpServer::AcceptLoop() {
  while (!stop_) {
    pollfd fds[2] = {{listen_fd_, POLLIN, 0}, {wake_pipe_[0], POLLIN, 0}};
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (stop_ || (fds[1].revents & POLLIN)) break;
    if (!(fds[0].revents & POLLIN)) continue;
    const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) continue;
    {
      std::lock_guard<std::mutex> lock(conn_mutex_);
      if (open_connections_ >= kMaxConnections) {
        SendStatus(fd, 503, "Service Unavailable");
        close(fd);
        continue;
      }
      ++open_connections_;
    }
    std::thread([this, fd] {
      Serve(fd);
      close(fd);
      std::lock_guard<std::mutex> lock(conn_mutex_);
      --open_connections_;
      conn_cv_.notify_all();
    }).detach();
  }
}

void StaticHttpServer::Serve(int fd) {
  // read the request head (up to the blank line), bounded in size and time
  std::string request;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(kRequestTimeoutMs);
  char buf[4096];
  while (request.find("\r\n\r\n") == std::string::npos) {
    const int left = static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                          deadline - std::chrono::steady_clock::now())
                                          .count());
    if (left <= 0 || stop_) return;
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, left) <= 0) return;
    const ssize_t n = recv(fd, buf, sizeof buf, 0);
    if (n <= 0) return;
    request.append(buf, static_cast<size_t>(n));
    if (request.size() > kMaxRequestBytes)
      return SendStatus(fd, 431, "Request Header Fields Too Large");
  }
  std::istringstream line(request.substr(0, request.find("\r\n")));
  std::string method, target, version;
  line >> method >> target >> version;
  if (version.rfind("HTTP/", 0) != 0 || target.empty() || target[0] != '/') {
    return SendStatus(fd, 400, "Bad Request");
  }
  if (method != "GET" && method != "HEAD")
    return SendStatus(fd, 405, "Method Not Allowed", "Allow: GET, HEAD\r\n");
  ++requests_;
  std::string path;
  if (!UrlDecode(target.substr(0, target.find_first_of("?#")), &path))
    return SendStatus(fd, 400, "Bad Request");
  if (path == "/") {
    std::string redirect;
    {
      std::lock_guard<std::mutex> lock(redirect_mutex_);
      redirect = redirect_root_;
    }
    if (!redirect.empty()) return SendStatus(fd, 302, "Found", "Location: " + redirect + "\r\n");
    path = "/vnc.html";
  }
  // no way out of the root: no "..", no backslashes, no hidden files
  if (path.find("..") != std::string::npos || path.find('\\') != std::string::npos ||
      path.find("/.") != std::string::npos) {
    return SendStatus(fd, 404, "Not Found");
  }
  const std::string file = root_ + path;
  struct stat st {};
  if (stat(file.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return SendStatus(fd, 404, "Not Found");
  std::ifstream in(file, std::ios::binary);
  if (!in) return SendStatus(fd, 404, "Not Found");
  std::ostringstream head;
  head << "HTTP/1.1 200 OK\r\nContent-Type: " << ContentType(path)
       << "\r\nContent-Length: " << st.st_size
       << "\r\nCache-Control: no-cache\r\nX-Content-Type-Options: nosniff\r\nConnection: "
          "close\r\n\r\n";
  const std::string h = head.str();
  if (!SendAll(fd, h.data(), h.size()) || method == "HEAD") return;
  std::vector<char> chunk(65536);
  while (in && !stop_) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto n = in.gcount();
    if (n <= 0 || !SendAll(fd, chunk.data(), static_cast<size_t>(n))) return;
  }
}

}  // namespace qscope::serve
