// Comparing directory trees file by file: JSON files without their wall-clock "seconds".
#pragma once

#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "store/atomic_file.h"

namespace qscope::test {

// Every file under `a` exists under `b` with the same content (JSON without "seconds").
inline void RequireSameFiles(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  int files = 0;
  for (const auto& it : fs::recursive_directory_iterator(a)) {
    if (!it.is_regular_file()) continue;
    const fs::path rel = fs::relative(it.path(), a);
    INFO("file " << rel.string());
    REQUIRE(fs::exists(fs::path(b) / rel));
    std::string x = ReadFile(it.path().string()), y = ReadFile((fs::path(b) / rel).string());
    if (it.path().extension() == ".json") {
      auto jx = nlohmann::json::parse(x), jy = nlohmann::json::parse(y);
      jx.erase("seconds");
      jy.erase("seconds");
      x = jx.dump();
      y = jy.dump();
    }
    CHECK(x == y);
    ++files;
  }
  CHECK(files > 0);
}

// Both ways: the same set of files with the same contents.
inline void RequireSameTrees(const std::string& a, const std::string& b) {
  RequireSameFiles(a, b);
  RequireSameFiles(b, a);
}

}  // namespace qscope::test
