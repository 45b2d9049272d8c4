#include "core/pickle/array.h"

#include <algorithm>
#include <bit>
#include <cstring>

namespace s4d::py {
namespace {

template <typename S>
S loadElement(const std::uint8_t* p, bool swap) {
  S s;
  if (!swap) {
    std::memcpy(&s, p, sizeof(S));
    return s;
  }
  std::uint8_t tmp[sizeof(S)];
  for (std::size_t i = 0; i < sizeof(S); ++i) tmp[i] = p[sizeof(S) - 1 - i];
  std::memcpy(&s, tmp, sizeof(S));
  return s;
}

template <typename T, typename S>
void convertAll(const Array& a, std::vector<T>& out) {
  const bool swap = a.bigEndian && sizeof(S) > 1 && std::endian::native == std::endian::little;
  const std::uint8_t* p = a.data.data();
  for (std::size_t i = 0; i < out.size(); ++i) {
    if constexpr (std::is_same_v<S, bool>) {
      out[i] = static_cast<T>(p[i] != 0);
    } else {
      out[i] = static_cast<T>(loadElement<S>(p + i * sizeof(S), swap));
    }
  }
}

template <typename T>
void convertHalf(const Array& a, std::vector<T>& out) {
  const bool swap = a.bigEndian && std::endian::native == std::endian::little;
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = static_cast<T>(halfToFloat(loadElement<std::uint16_t>(a.data.data() + 2 * i, swap)));
}

// Memory order (Fortran) -> C order.
template <typename T>
std::vector<T> fortranToC(const std::vector<T>& f, const std::vector<std::int64_t>& shape) {
  std::vector<T> c(f.size());
  const std::size_t n = shape.size();
  std::vector<std::size_t> fStride(n);
  std::size_t s = 1;
  for (std::size_t d = 0; d < n; ++d) {
    fStride[d] = s;
    s *= static_cast<std::size_t>(shape[d]);
  }
  std::vector<std::int64_t> idx(n, 0);
  for (std::size_t ci = 0; ci < c.size(); ++ci) {
    std::size_t fi = 0;
    for (std::size_t d = 0; d < n; ++d) fi += static_cast<std::size_t>(idx[d]) * fStride[d];
    c[ci] = f[fi];
    for (std::size_t d = n; d-- > 0;) {  // advance the C-order counter, last axis fastest
      if (++idx[d] < shape[d]) break;
      idx[d] = 0;
    }
  }
  return c;
}

}  // namespace

std::size_t Array::size() const {
  std::size_t n = 1;
  for (const auto d : shape) n *= static_cast<std::size_t>(d < 0 ? 0 : d);
  return n;
}

std::string shapeToString(const std::vector<std::int64_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i) s += ",";
    s += shape[i] < 0 ? std::string("N") : std::to_string(shape[i]);
  }
  if (shape.size() == 1) s += ",";
  return s + ")";
}

std::string Array::shapeString() const {
  return shapeToString(shape);
}

template <typename T>
std::vector<T> Array::toVector() const {
  std::vector<T> out(size());
  if (dtype == DType::Object) {
    for (std::size_t i = 0; i < out.size() && i < objects.size(); ++i) {
      const Value& v = objects[i];
      if (!v.isNumber())
        throw TypeMismatch("object array holds a " + std::string(kindName(v.kind())));
      if constexpr (std::is_floating_point_v<T>)
        out[i] = static_cast<T>(v.toDouble());
      else
        out[i] = static_cast<T>(v.toInt());
    }
  } else {
    if (data.size() < out.size() * itemSize(dtype))
      throw TypeMismatch("array data is shorter than its shape " + shapeString());
    switch (dtype) {
      case DType::Bool:
        convertAll<T, bool>(*this, out);
        break;
      case DType::Int8:
        convertAll<T, std::int8_t>(*this, out);
        break;
      case DType::Int16:
        convertAll<T, std::int16_t>(*this, out);
        break;
      case DType::Int32:
        convertAll<T, std::int32_t>(*this, out);
        break;
      case DType::Int64:
        convertAll<T, std::int64_t>(*this, out);
        break;
      case DType::UInt8:
        convertAll<T, std::uint8_t>(*this, out);
        break;
      case DType::UInt16:
        convertAll<T, std::uint16_t>(*this, out);
        break;
      case DType::UInt32:
        convertAll<T, std::uint32_t>(*this, out);
        break;
      case DType::UInt64:
        convertAll<T, std::uint64_t>(*this, out);
        break;
      case DType::Float16:
        convertHalf<T>(*this, out);
        break;
      case DType::Float32:
        convertAll<T, float>(*this, out);
        break;
      case DType::Float64:
        convertAll<T, double>(*this, out);
        break;
      case DType::Object:
        break;
    }
  }
  if (fortranOrder && shape.size() > 1) return fortranToC(out, shape);
  return out;
}

template <typename T>
Array Array::fromValues(std::vector<std::int64_t> shape, std::span<const T> values) {
  Array a;
  a.dtype = dtypeOf<T>();
  a.shape = std::move(shape);
  if (a.size() != values.size())
    throw TypeMismatch("shape " + a.shapeString() + " does not hold " +
                       std::to_string(values.size()) + " values");
  a.data.resize(values.size() * sizeof(T));
  if constexpr (std::is_same_v<T, bool>) {
    for (std::size_t i = 0; i < values.size(); ++i) a.data[i] = values[i] ? 1 : 0;
  } else if (!values.empty()) {
    std::memcpy(a.data.data(), values.data(), a.data.size());
  }
  return a;
}

bool Array::operator==(const Array& other) const {
  const bool orderMatters = elementBytes() > 1 && dtype != DType::Object;
  return dtype == other.dtype && (!orderMatters || bigEndian == other.bigEndian) &&
         fortranOrder == other.fortranOrder && shape == other.shape && data == other.data &&
         objects == other.objects;
}

#define S4D_ARRAY_INSTANTIATE(T)                      \
  template std::vector<T> Array::toVector<T>() const; \
  template Array Array::fromValues<T>(std::vector<std::int64_t>, std::span<const T>);
S4D_ARRAY_INSTANTIATE(bool)
S4D_ARRAY_INSTANTIATE(std::int8_t)
S4D_ARRAY_INSTANTIATE(std::int16_t)
S4D_ARRAY_INSTANTIATE(std::int32_t)
S4D_ARRAY_INSTANTIATE(std::int64_t)
S4D_ARRAY_INSTANTIATE(std::uint8_t)
S4D_ARRAY_INSTANTIATE(std::uint16_t)
S4D_ARRAY_INSTANTIATE(std::uint32_t)
S4D_ARRAY_INSTANTIATE(std::uint64_t)
S4D_ARRAY_INSTANTIATE(float)
S4D_ARRAY_INSTANTIATE(double)
#undef S4D_ARRAY_INSTANTIATE

}  // namespace s4d::py
