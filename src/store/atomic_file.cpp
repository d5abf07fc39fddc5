#include "store/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace qscope {
namespace {

std::string ErrnoText() { return std::strerror(errno); }

}  // namespace

void WriteFileAtomic(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw StoreError(path + ": cannot create file: " + ErrnoText());
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (w < 0) {
      if (errno == EINTR) continue;
      const std::string why = ErrnoText();
      ::close(fd);
      ::unlink(tmp.c_str());
      throw StoreError(path + ": write failed: " + why);
    }
    written += static_cast<size_t>(w);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string why = ErrnoText();
    ::unlink(tmp.c_str());
    throw StoreError(path + ": flush failed: " + why);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = ErrnoText();
    ::unlink(tmp.c_str());
    throw StoreError(path + ": rename failed: " + why);
  }
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw StoreError(path + ": cannot open: " + ErrnoText());
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw StoreError(path + ": read failed");
  return ss.str();
}

void MakeDirectories(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) throw StoreError(path + ": cannot create directory: " + ec.message());
}

bool PathExists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

void CheckWritable(const std::string& path) {
  std::filesystem::path p(path);
  std::filesystem::path dir = p.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw StoreError(path + ": directory " + dir.string() + " does not exist");
  }
  if (std::filesystem::is_directory(p, ec)) throw StoreError(path + ": is a directory");
  if (::access(dir.c_str(), W_OK) != 0) {
    throw StoreError(path + ": directory " + dir.string() + " is not writable");
  }
}

}  // namespace qscope
