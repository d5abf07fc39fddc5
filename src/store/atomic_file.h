// Files are written whole or not at all: data goes to a temporary file beside the target,
// is flushed to disk, then renamed over it, so a crash or a full disk never leaves a
// truncated file under the real name.
#pragma once

#include <stdexcept>
#include <string>

namespace qscope {

// Raised for any file problem; the message names the file and what is wrong.
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes `bytes` to `path` atomically. Throws StoreError naming the path on failure.
void WriteFileAtomic(const std::string& path, const std::string& bytes);

// Reads a whole file. Throws StoreError naming the path when it is missing or unreadable.
std::string ReadFile(const std::string& path);

// Creates a directory and its parents (no error if it exists).
void MakeDirectories(const std::string& path);

// True when a file or directory exists at `path`.
bool PathExists(const std::string& path);

// Checks that a new file could be created at `path` (its directory exists and is writable),
// without leaving anything behind. Throws StoreError otherwise.
void CheckWritable(const std::string& path);

}  // namespace qscope
