#pragma once
// numpy .npy arrays: format versions 1.0, 2.0 and 3.0; dtypes bool, int8-64, uint8-64,
// float32/64 in either byte order; C or Fortran memory order.
//
// After reading, the bytes are in the machine's (little-endian) order; the memory order of
// the file (C or Fortran) is kept and reported by fortranOrder(). The typed accessors
// (toDoubles(), ...) always return values in C (row-major) order.

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace s4d {

enum class NpyKind : char { Bool = 'b', Int = 'i', UInt = 'u', Float = 'f' };

struct NpyDType {
  NpyKind kind = NpyKind::Float;
  int itemSize = 8;  // bytes per element

  // numpy's descr string for writing: "<f8", "|u1", "|b1", ...
  std::string descr() const;
  bool operator==(const NpyDType&) const = default;

  template <class T>
  static NpyDType of();
};

// One n-dimensional array. file() and name() say where it came from, for error messages.
class NpyArray {
 public:
  NpyArray() = default;
  // Zero-filled array; throws FormatError(file, ...) when the size is over the limits.
  NpyArray(NpyDType dtype, std::vector<std::uint64_t> shape, bool fortranOrder = false);

  // Copies `values` (count = product of shape, in the given memory order).
  template <class T>
  static NpyArray fromValues(std::vector<std::uint64_t> shape, std::span<const T> values,
                             bool fortranOrder = false);

  const NpyDType& dtype() const { return dtype_; }
  const std::vector<std::uint64_t>& shape() const { return shape_; }
  std::size_t ndim() const { return shape_.size(); }
  std::uint64_t dim(std::size_t i) const { return shape_.at(i); }
  std::uint64_t count() const;  // number of elements (1 for a 0-d array)
  bool fortranOrder() const { return fortranOrder_; }

  std::span<const std::uint8_t> bytes() const { return bytes_; }
  std::span<std::uint8_t> mutableBytes() { return bytes_; }

  // Elements converted to the requested type, in C order (bool -> 0/1). Integers too large
  // for the target lose precision as a static_cast would.
  std::vector<double> toDoubles() const;
  std::vector<float> toFloats() const;
  std::vector<std::int64_t> toInt64s() const;
  // Element `index` (C-order flat index) as double.
  double valueAt(std::uint64_t cIndex) const;

  // Shape checks: `dims` lists the expected sizes, -1 for "any". On mismatch throws
  // FormatError(file(), "array 'name': shape (a, b) but expected (24, any)").
  void expectShape(std::initializer_list<std::int64_t> dims) const;
  void expectNdim(std::size_t n) const;
  // Throws unless the dtype is a number (bool included) and the values are finite.
  void expectFinite() const;
  std::string shapeString() const;  // "(24, 6890)", "()" for 0-d

  const std::string& file() const { return file_; }
  const std::string& name() const { return name_; }
  void setOrigin(std::string file, std::string name) {
    file_ = std::move(file);
    name_ = std::move(name);
  }

 private:
  NpyDType dtype_;
  std::vector<std::uint64_t> shape_;
  bool fortranOrder_ = false;
  std::vector<std::uint8_t> bytes_;
  std::string file_;
  std::string name_;
};

// "(24, 6890)", "(3,)", "()".
std::string npyShapeString(const std::vector<std::uint64_t>& shape);

// The parsed header of a .npy stream.
struct NpyHeader {
  NpyDType dtype;
  bool bigEndian = false;
  bool fortranOrder = false;
  std::vector<std::uint64_t> shape;
};

// Parses the header dictionary text ("{'descr': '<f8', 'fortran_order': False, ...}").
// `file` and `name` are used in error messages.
NpyHeader parseNpyHeaderDict(std::string_view dict, const std::string& file,
                             const std::string& name);
// The complete preamble (magic, version, length, padded dictionary) for `array`: version
// 1.0 when the dictionary fits in 65535 bytes, 2.0 otherwise; total length a multiple of 64.
std::string encodeNpyPreamble(const NpyArray& array);

NpyArray readNpy(const std::filesystem::path& path);
void writeNpy(const std::filesystem::path& path, const NpyArray& array);

template <class T>
NpyDType NpyDType::of() {
  if constexpr (std::is_same_v<T, bool>)
    return {NpyKind::Bool, 1};
  else if constexpr (std::is_floating_point_v<T>)
    return {NpyKind::Float, int(sizeof(T))};
  else if constexpr (std::is_signed_v<T>)
    return {NpyKind::Int, int(sizeof(T))};
  else
    return {NpyKind::UInt, int(sizeof(T))};
}

template <class T>
NpyArray NpyArray::fromValues(std::vector<std::uint64_t> shape, std::span<const T> values,
                              bool fortranOrder) {
  static_assert(std::is_arithmetic_v<T>);
  NpyArray array(NpyDType::of<T>(), std::move(shape), fortranOrder);
  if (values.size() != array.count())
    throw std::invalid_argument("NpyArray::fromValues: " + std::to_string(values.size()) +
                                " values for shape " + array.shapeString());
  if (!values.empty()) std::memcpy(array.bytes_.data(), values.data(), values.size_bytes());
  return array;
}

}  // namespace s4d
