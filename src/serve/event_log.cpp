#include "serve/event_log.h"

#include <cstdio>

namespace qscope::serve {

EventLog::EventLog(Sink sink) : sink_(std::move(sink)) {
  if (!sink_) {
    sink_ = [](const std::string& line) {
      std::fprintf(stderr, "%s\n", line.c_str());
      std::fflush(stderr);
    };
  }
}

void EventLog::Note(const std::string& kind, const std::string& message,
                    std::chrono::milliseconds quiet) {
  const auto now = std::chrono::steady_clock::now();
  std::string line;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto [it, fresh] = kinds_.try_emplace(kind);
    Kind& k = it->second;
    if (!fresh && now - k.last < quiet) {
      ++k.held;
      return;
    }
    line = "qscope serve: " + message;
    if (k.held > 0) line += " (and " + std::to_string(k.held) + " more like it before)";
    k.held = 0;
    k.last = now;
    ++printed_;
    if (kinds_.size() > 4096) kinds_.clear();  // kinds keyed by peer must not grow for ever
  }
  sink_(line);
}

long EventLog::printed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return printed_;
}

}  // namespace qscope::serve
