// Owners of file descriptors: a descriptor is closed by the object that holds it, whatever path
// (return, exception) leaves the scope. Constructors that acquire several descriptors hold each in
// one of these, so a throw half way leaks nothing.
#pragma once

#include <unistd.h>

#include <utility>

namespace qscope::serve {

class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  ~UniqueFd() { Reset(); }
  UniqueFd(UniqueFd&& other) noexcept : fd_(other.Release()) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept {
    if (this != &other) Reset(other.Release());
    return *this;
  }
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;

  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  explicit operator bool() const { return valid(); }
  // Gives up ownership; the caller closes the descriptor.
  int Release() { return std::exchange(fd_, -1); }
  void Reset(int fd = -1) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = fd;
  }

 private:
  int fd_ = -1;
};

// A pipe used to wake a poll() loop: Wake() makes the read end readable (and stays so).
class WakePipe {
 public:
  WakePipe();  // throws std::runtime_error when pipe2 fails
  int read_fd() const { return read_.get(); }
  void Wake() const;

 private:
  UniqueFd read_, write_;
};

// A connected pair of Unix stream sockets (close-on-exec). Throws std::runtime_error.
std::pair<UniqueFd, UniqueFd> MakeSocketPair();

// Number of open descriptors of this process (entries of /proc/self/fd), for leak checks.
int CountOpenFds();

}  // namespace qscope::serve
