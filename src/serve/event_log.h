// The server's own log lines ("qscope serve: ..." on stderr): events a person running the server
// should know about (refused viewers, failed logins, dropped connections). A flood of the same
// event prints once, then at most once per quiet period with the count held back, so an attacker
// cannot fill the terminal or the disk.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <string>

namespace qscope::serve {

class EventLog {
 public:
  using Sink = std::function<void(const std::string& line)>;
  // `sink` receives whole lines without the newline; the default writes them to stderr.
  explicit EventLog(Sink sink = {});

  // Prints "qscope serve: <message>" unless an event of the same `kind` was printed less than
  // `quiet` ago; then it is only counted, and the next one printed says how many were held back.
  void Note(const std::string& kind, const std::string& message,
            std::chrono::milliseconds quiet = std::chrono::seconds(60));
  // Lines printed so far (for tests).
  long printed() const;

 private:
  struct Kind {
    std::chrono::steady_clock::time_point last;
    long held = 0;
  };
  Sink sink_;
  mutable std::mutex mutex_;
  std::map<std::string, Kind> kinds_;
  long printed_ = 0;
};

}  // namespace qscope::serve
