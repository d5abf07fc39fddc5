// NumPy .npy files (format version 1.0, little-endian, C order), written atomically and read
// with validation, so runs can be opened with numpy.load.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace qscope {

// An array in memory: raw little-endian bytes plus the numpy dtype string ("<f8", "|u1", ...).
struct NpyArray {
  std::string dtype;           // e.g. "<f8", "<f4", "<i4", "<i8", "|u1"
  std::vector<int64_t> shape;  // C order
  std::string data;            // product(shape) * itemsize bytes

  int64_t NumElements() const;
  int ItemSize() const;
};

// Serialises an array to .npy bytes.
std::string EncodeNpy(const NpyArray& array);
// Parses .npy bytes; `name` is used in error messages. Throws StoreError.
NpyArray DecodeNpy(const std::string& bytes, const std::string& name);

void WriteNpy(const std::string& path, const NpyArray& array);
NpyArray ReadNpy(const std::string& path);

// Typed helpers. The dtype is derived from T (double, float, int32_t, int64_t, uint8_t).
template <typename T>
NpyArray MakeNpy(const std::vector<T>& values, std::vector<int64_t> shape);
template <typename T>
std::vector<T> NpyValues(const NpyArray& array, const std::string& name);

// Reads `path` and checks dtype and shape (-1 in `expected_shape` matches any extent).
template <typename T>
std::vector<T> ReadNpyChecked(const std::string& path, const std::vector<int64_t>& expected_shape,
                              std::vector<int64_t>* shape_out = nullptr);

}  // namespace qscope
