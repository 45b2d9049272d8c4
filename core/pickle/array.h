#pragma once
// A numpy ndarray as stored in a pickle: dtype, byte order, memory order, shape and the
// raw element bytes exactly as numpy wrote them (so a round trip is byte-identical).
// toVector<T>() converts any numeric dtype to T in C (row-major) order.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/pickle/dtype.h"
#include "core/pickle/value.h"

namespace s4d::py {

struct Array {
  DType dtype = DType::Float64;
  bool bigEndian = false;     // byte order of `data` (numpy '>'); ignored for 1-byte types
  bool fortranOrder = false;  // `data` is column-major
  std::vector<std::int64_t> shape;
  std::vector<std::uint8_t> data;  // element bytes, size() * itemSize(dtype); empty for Object
  List objects;                    // dtype Object: the elements in memory order

  // Product of the shape (1 for shape ()).
  std::size_t size() const;
  std::size_t ndim() const { return shape.size(); }
  std::size_t elementBytes() const { return itemSize(dtype); }
  std::string shapeString() const;  // "(20,72)", "()", "(3,)"

  // All elements converted to T (static_cast from the stored type), in C order.
  // Throws TypeMismatch for Object arrays whose elements are not numbers.
  template <typename T>
  std::vector<T> toVector() const;

  // A C-order native little-endian array from values.
  template <typename T>
  static Array fromValues(std::vector<std::int64_t> shape, std::span<const T> values);
  template <typename T>
  static Array fromValues(std::vector<std::int64_t> shape, const std::vector<T>& values) {
    if constexpr (std::is_same_v<T, bool>) {  // std::vector<bool> has no data()
      std::unique_ptr<bool[]> copy(new bool[values.size()]);
      std::copy(values.begin(), values.end(), copy.get());
      return fromValues<bool>(std::move(shape), std::span<const bool>(copy.get(), values.size()));
    } else {
      return fromValues<T>(std::move(shape), std::span<const T>(values.data(), values.size()));
    }
  }

  bool operator==(const Array& other) const;
};

std::string shapeToString(const std::vector<std::int64_t>& shape);

}  // namespace s4d::py
