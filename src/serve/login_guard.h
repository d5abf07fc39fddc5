// Exponential back-off after failed VNC logins, per client address: after the n-th failure in a
// row a client waits base * 2^(n-1) (capped) before its next attempt counts; attempts inside the
// wait are refused without checking the password, so guessing gains nothing from speed. A good
// login clears the record. Thread-safe; time is passed in (tests use their own clock).
#pragma once

#include <chrono>
#include <map>
#include <mutex>
#include <string>

namespace qscope::serve {

class EventLog;

// "0.3 s", "8 s", "300 s": a wait as a person reads it.
std::string FormatWait(std::chrono::milliseconds wait);

class LoginGuard {
 public:
  using Clock = std::chrono::steady_clock;
  LoginGuard(std::chrono::milliseconds base, std::chrono::milliseconds max, EventLog* log);

  // How long `peer` must still wait before a login attempt may be checked (0 = now).
  std::chrono::milliseconds Wait(const std::string& peer, Clock::time_point now) const;
  // A wrong password from `peer`: the next wait doubles (logged once per failure).
  void Failed(const std::string& peer, Clock::time_point now);
  // A good password: the record of `peer` is cleared.
  void Succeeded(const std::string& peer);
  // Failures in a row of `peer`.
  int failures(const std::string& peer) const;

 private:
  struct Record {
    int failures = 0;
    Clock::time_point until;
  };
  std::chrono::milliseconds base_, max_;
  EventLog* log_;
  mutable std::mutex mutex_;
  std::map<std::string, Record> records_;
};

}  // namespace qscope::serve
