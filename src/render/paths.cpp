#include "render/paths.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>

namespace qscope::render {

static std::string ExecutableDir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return ".";
  std::string p(buf, static_cast<size_t>(n));
  const size_t slash = p.rfind('/');
  return slash == std::string::npos ? "." : p.substr(0, slash);
}

std::vector<std::string> DataDirCandidates(const std::string& subdir, const char* env_var) {
  std::vector<std::string> dirs;
  if (const char* env = env_var ? std::getenv(env_var) : nullptr; env && *env)
    dirs.emplace_back(env);
  dirs.push_back(std::string(QSCOPE_SOURCE_DIR) + "/" + subdir);
  const std::string exe = ExecutableDir();
  dirs.push_back(exe + "/" + subdir);
  dirs.push_back(exe + "/../share/qscope/" + subdir);
  return dirs;
}

std::string FindDataFile(const std::string& subdir, const char* env_var, const std::string& name,
                         std::vector<std::string>* tried) {
  for (const std::string& dir : DataDirCandidates(subdir, env_var)) {
    const std::string path = dir + "/" + name;
    if (tried) tried->push_back(path);
    if (std::ifstream(path).good()) return path;
  }
  return {};
}

}  // namespace qscope::render
