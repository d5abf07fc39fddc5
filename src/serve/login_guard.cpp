#include "serve/login_guard.h"

#include <algorithm>

#include "serve/event_log.h"

namespace qscope::serve {

namespace {
constexpr size_t kMaxRecords = 4096;  // addresses remembered; the oldest wait is forgotten first
}

std::string FormatWait(std::chrono::milliseconds wait) {
  const long ms = static_cast<long>(wait.count());
  if (ms >= 10000) return std::to_string((ms + 999) / 1000) + " s";
  const long tenths = (ms + 99) / 100;
  return std::to_string(tenths / 10) + (tenths % 10 ? "." + std::to_string(tenths % 10) : "") +
         " s";
}

LoginGuard::LoginGuard(std::chrono::milliseconds base, std::chrono::milliseconds max, EventLog* log)
    : base_(base), max_(max), log_(log) {}

std::chrono::milliseconds LoginGuard::Wait(const std::string& peer, Clock::time_point now) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = records_.find(peer);
  if (it == records_.end() || now >= it->second.until) return std::chrono::milliseconds(0);
  return std::chrono::ceil<std::chrono::milliseconds>(it->second.until - now);
}

void LoginGuard::Failed(const std::string& peer, Clock::time_point now) {
  std::chrono::milliseconds wait;
  int failures;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (records_.size() >= kMaxRecords && !records_.count(peer)) {
      const auto oldest = std::min_element(records_.begin(), records_.end(), [](auto& a, auto& b) {
        return a.second.until < b.second.until;
      });
      records_.erase(oldest);
    }
    Record& r = records_[peer];
    failures = ++r.failures;
    wait = base_;
    for (int i = 1; i < failures && wait < max_; ++i) wait *= 2;
    wait = std::min(wait, max_);
    r.until = now + wait;
  }
  if (log_) {
    // one line per failed login (not per byte or per refused retry)
    log_->Note("login-failed " + peer,
               "wrong VNC password from " + peer + " (" + std::to_string(failures) +
                   " in a row); its next attempt waits " + FormatWait(wait),
               std::chrono::milliseconds(0));
  }
}

void LoginGuard::Succeeded(const std::string& peer) {
  std::lock_guard<std::mutex> lock(mutex_);
  records_.erase(peer);
}

int LoginGuard::failures(const std::string& peer) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = records_.find(peer);
  return it == records_.end() ? 0 : it->second.failures;
}

}  // namespace qscope::serve
