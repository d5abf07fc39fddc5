// Run-time locations of the data directories (shaders/, assets/): an environment variable,
// then the source tree the binary was built from, then next to the executable.
#pragma once

#include <string>
#include <vector>

namespace qscope::render {

// Candidate directories for `subdir` ("shaders" or "assets"), in search order.
// `env_var` (e.g. "QSCOPE_SHADER_DIR") overrides when set.
std::vector<std::string> DataDirCandidates(const std::string& subdir, const char* env_var);

// First candidate holding `name`; empty when none does. `tried` gets every path looked at.
std::string FindDataFile(const std::string& subdir, const char* env_var, const std::string& name,
                         std::vector<std::string>* tried);

}  // namespace qscope::render
