// qscope's version, recorded in every file it writes.
#pragma once

namespace qscope {
constexpr const char* kVersion = "0.1.0";
// Version of the on-disk layouts (data set, run directory); bumped on incompatible changes.
constexpr int kFormatVersion = 1;
}  // namespace qscope
