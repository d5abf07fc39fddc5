#include "store/npy.h"

#include <cstring>
#include <sstream>

#include "store/atomic_file.h"

namespace qscope {
namespace {

template <typename T>
const char* DtypeOf();
template <>
const char* DtypeOf<double>() {
  return "<f8";
}
template <>
const char* DtypeOf<float>() {
  return "<f4";
}
template <>
const char* DtypeOf<int32_t>() {
  return "<i4";
}
template <>
const char* DtypeOf<int64_t>() {
  return "<i8";
}
template <>
const char* DtypeOf<uint8_t>() {
  return "|u1";
}

std::string ShapeText(const std::vector<int64_t>& shape) {
  std::ostringstream s;
  s << "(";
  for (size_t i = 0; i < shape.size(); ++i) s << (i ? ", " : "") << shape[i];
  if (shape.size() == 1) s << ",";
  s << ")";
  return s.str();
}

// Value of a key in numpy's header dict, e.g. 'descr': '<f8' -> <f8 (quotes stripped).
bool HeaderField(const std::string& header, const std::string& key, std::string* value) {
  const std::string pattern = "'" + key + "':";
  const size_t p = header.find(pattern);
  if (p == std::string::npos) return false;
  size_t i = p + pattern.size();
  while (i < header.size() && header[i] == ' ') ++i;
  if (i >= header.size()) return false;
  if (header[i] == '\'') {
    const size_t e = header.find('\'', i + 1);
    if (e == std::string::npos) return false;
    *value = header.substr(i + 1, e - i - 1);
  } else if (header[i] == '(') {
    const size_t e = header.find(')', i);
    if (e == std::string::npos) return false;
    *value = header.substr(i + 1, e - i - 1);
  } else {
    const size_t e = header.find_first_of(",}", i);
    if (e == std::string::npos) return false;
    *value = header.substr(i, e - i);
  }
  return true;
}

}  // namespace

int64_t NpyArray::NumElements() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

int NpyArray::ItemSize() const {
  if (dtype.size() < 3) return 0;
  return std::atoi(dtype.c_str() + 2);
}

std::string EncodeNpy(const NpyArray& array) {
  std::string header = "{'descr': '" + array.dtype +
                       "', 'fortran_order': False, 'shape': " + ShapeText(array.shape) + ", }";
  // magic (6) + version (2) + header length (2) + header, padded with spaces to a multiple of
  // 64 and ended by a newline, as numpy writes it
  const size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  std::string out = "\x93NUMPY";
  out.push_back('\x01');
  out.push_back('\x00');
  const uint16_t len = static_cast<uint16_t>(header.size());
  out.push_back(static_cast<char>(len & 0xff));
  out.push_back(static_cast<char>(len >> 8));
  out += header;
  out += array.data;
  return out;
}

namespace {

// The header's text after the magic and version: *offset is where it starts, *header_len its
// length (version 1: 2-byte length, versions 2 and 3: 4-byte length, little-endian).
void HeaderBounds(const std::string& bytes, const std::string& name, size_t* offset,
                  size_t* header_len) {
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) {
    throw StoreError(name + ": not a .npy file (bad magic)");
  }
  const int major = static_cast<unsigned char>(bytes[6]);
  if (major == 1) {
    *header_len =
        static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
    *offset = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw StoreError(name + ": truncated .npy header");
    *header_len = 0;
    for (int i = 0; i < 4; ++i)
      *header_len |= static_cast<size_t>(static_cast<unsigned char>(bytes[8 + i])) << (8 * i);
    *offset = 12;
  } else {
    throw StoreError(name + ": unsupported .npy version " + std::to_string(major));
  }
  if (bytes.size() < *offset + *header_len) throw StoreError(name + ": truncated .npy header");
}

// "(3, 5)", "(7,)", "()" -> dimensions.
std::vector<int64_t> ParseShape(const std::string& shape, const std::string& name) {
  std::vector<int64_t> dims;
  std::istringstream ss(shape);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    const size_t b = tok.find_first_not_of(' ');
    if (b == std::string::npos) continue;
    char* end = nullptr;
    const long long v = std::strtoll(tok.c_str() + b, &end, 10);
    if (v < 0 || (end && *end != '\0' && *end != ' '))
      throw StoreError(name + ": bad shape (" + shape + ")");
    dims.push_back(v);
  }
  return dims;
}

}  // namespace

NpyArray DecodeNpy(const std::string& bytes, const std::string& name) {
  size_t offset = 0, header_len = 0;
  HeaderBounds(bytes, name, &offset, &header_len);
  const std::string header = bytes.substr(offset, header_len);
  NpyArray a;
  std::string fortran, shape;
  if (!HeaderField(header, "descr", &a.dtype) || !HeaderField(header, "fortran_order", &fortran) ||
      !HeaderField(header, "shape", &shape)) {
    throw StoreError(name + ": malformed .npy header");
  }
  if (fortran != "False") throw StoreError(name + ": Fortran-ordered arrays are not supported");
  if (a.dtype != "<f8" && a.dtype != "<f4" && a.dtype != "<i4" && a.dtype != "<i8" &&
      a.dtype != "|u1") {
    throw StoreError(name + ": unsupported dtype " + a.dtype);
  }
  a.shape = ParseShape(shape, name);
  const size_t need = static_cast<size_t>(a.NumElements()) * a.ItemSize();
  const size_t have = bytes.size() - offset - header_len;
  if (have != need) {
    throw StoreError(name + ": truncated or oversized data: expected " + std::to_string(need) +
                     " bytes for shape " + ShapeText(a.shape) + ", found " + std::to_string(have));
  }
  a.data = bytes.substr(offset + header_len);
  return a;
}

void WriteNpy(const std::string& path, const NpyArray& array) {
  WriteFileAtomic(path, EncodeNpy(array));
}

NpyArray ReadNpy(const std::string& path) { return DecodeNpy(ReadFile(path), path); }

template <typename T>
NpyArray MakeNpy(const std::vector<T>& values, std::vector<int64_t> shape) {
  NpyArray a;
  a.dtype = DtypeOf<T>();
  a.shape = std::move(shape);
  if (a.NumElements() != static_cast<int64_t>(values.size())) {
    throw StoreError("MakeNpy: shape does not match the number of values");
  }
  a.data.assign(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  return a;
}

template <typename T>
std::vector<T> NpyValues(const NpyArray& array, const std::string& name) {
  if (array.dtype != DtypeOf<T>()) {
    throw StoreError(name + ": dtype " + array.dtype + ", expected " + DtypeOf<T>());
  }
  std::vector<T> v(static_cast<size_t>(array.NumElements()));
  std::memcpy(v.data(), array.data.data(), v.size() * sizeof(T));
  return v;
}

template <typename T>
std::vector<T> ReadNpyChecked(const std::string& path, const std::vector<int64_t>& expected_shape,
                              std::vector<int64_t>* shape_out) {
  const NpyArray a = ReadNpy(path);
  bool ok = a.shape.size() == expected_shape.size();
  for (size_t i = 0; ok && i < a.shape.size(); ++i) {
    ok = expected_shape[i] < 0 || expected_shape[i] == a.shape[i];
  }
  if (!ok) {
    throw StoreError(path + ": shape " + ShapeText(a.shape) + ", expected " +
                     ShapeText(expected_shape));
  }
  if (shape_out) *shape_out = a.shape;
  return NpyValues<T>(a, path);
}

#define QSCOPE_NPY_INSTANTIATE(T)                                                            \
  template NpyArray MakeNpy<T>(const std::vector<T>&, std::vector<int64_t>);                 \
  template std::vector<T> NpyValues<T>(const NpyArray&, const std::string&);                 \
  template std::vector<T> ReadNpyChecked<T>(const std::string&, const std::vector<int64_t>&, \
                                            std::vector<int64_t>*);
QSCOPE_NPY_INSTANTIATE(double)
QSCOPE_NPY_INSTANTIATE(float)
QSCOPE_NPY_INSTANTIATE(int32_t)
QSCOPE_NPY_INSTANTIATE(int64_t)
QSCOPE_NPY_INSTANTIATE(uint8_t)
#undef QSCOPE_NPY_INSTANTIATE

}  // namespace qscope
