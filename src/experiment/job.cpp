#include "experiment/job.h"

#include <cstdarg>
#include <cstdio>
#include <vector>

namespace qscope::experiment {
namespace {

std::string Describe(RequestError::Reason reason, const std::string& dir,
                     const std::string& detail) {
  using Reason = RequestError::Reason;
  switch (reason) {
    case Reason::kRunExists:
      return dir + ": already holds a run (resume it to continue)";
    case Reason::kSettingDiffers:
      return dir + "/run.json: has a different \"" + detail + "\" than requested";
    case Reason::kNothingToResume:
      return dir + ": no run to resume, and no settings to start one";
    case Reason::kNotWritable:
    case Reason::kIterationIncomplete:
      return dir + ": " + detail;
    case Reason::kNoRetrain:
      return detail + ": no such retrained net";
  }
  return dir + ": " + detail;
}

}  // namespace

RequestError::RequestError(Reason reason, const std::string& dir, const std::string& detail)
    : std::invalid_argument(Describe(reason, dir, detail)),
      reason_(reason),
      dir_(dir),
      detail_(detail) {}

std::string Printf(const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::vector<char> buf(n > 0 ? n + 1 : 1);
  std::vsnprintf(buf.data(), buf.size(), format, again);
  va_end(again);
  return std::string(buf.data(), n > 0 ? n : 0);
}

std::string FormatDuration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  if (s >= 3600) return Printf("%ldh%02ldm", s / 3600, (s / 60) % 60);
  if (s >= 60) return Printf("%ldm%02lds", s / 60, s % 60);
  return Printf("%lds", s);
}

}  // namespace qscope::experiment
