// What every experiment job shares: how it runs (threads, a progress log), the error for a
// request that does not fit the run directory it names, and the pieces of progress lines.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace qscope::experiment {

// Receives one line per finished step ("nfq seed 0: iteration 3/11 ..."), without newline.
using ProgressLog = std::function<void(const std::string& line)>;

// How an experiment job runs. Nothing here changes a number it writes.
struct JobControl {
  int num_threads = 0;  // 0 = all hardware threads; results do not depend on it
  ProgressLog log;      // progress lines; empty = quiet
};

// A request that does not fit what is on disk (rather than a failure of the work itself).
// reason() and the parts let a caller point at the option the request came from; what() says
// it in words, naming the directory.
class RequestError : public std::invalid_argument {
 public:
  enum class Reason {
    kRunExists,            // a run is there and the request does not resume it
    kSettingDiffers,       // the run's run.json has a different setting: detail() names it
    kNothingToResume,      // a resume without settings, and no run there
    kNotWritable,          // the directory cannot be created or written: detail() says why
    kIterationIncomplete,  // a named iteration is not complete: detail() says which
    kNoRetrain,            // a named retrained net does not exist: detail() is its directory
  };
  RequestError(Reason reason, const std::string& dir, const std::string& detail);
  Reason reason() const { return reason_; }
  const std::string& dir() const { return dir_; }
  const std::string& detail() const { return detail_; }

 private:
  Reason reason_;
  std::string dir_, detail_;
};

// printf into a std::string (progress lines).
std::string Printf(const char* format, ...) __attribute__((format(printf, 1, 2)));

// "1h02m", "3m05s", "12s".
std::string FormatDuration(double seconds);

}  // namespace qscope::experiment
