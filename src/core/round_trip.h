// Decimal text of a double that parses back to the same bits ("%.17g"), for file formats and
// cache keys. Header-only: the plot library and the store use it without linking the core.
#pragma once

#include <cstdio>
#include <string>

namespace qscope {

// "%.17g" of v: 17 significant digits always round-trip a double ("nan", "inf" as printf).
inline std::string FormatRoundTrip(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace qscope
