#pragma once
// The numpy element types the pickle reader understands, with numpy's spellings.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace s4d::py {

enum class DType : std::uint8_t {
  Bool,
  Int8,
  Int16,
  Int32,
  Int64,
  UInt8,
  UInt16,
  UInt32,
  UInt64,
  Float16,
  Float32,
  Float64,
  Object,  // elements are Values (numpy dtype('O'))
};

// Bytes per element (Object: 8, numpy's pointer size).
std::size_t itemSize(DType dtype);
// numpy's short name as numpy.dtype() receives it when unpickling: "b1", "i4", "f8", "O8".
std::string_view dtypeName(DType dtype);
// Parses "f8", "<f8", "float64", "d", "?", "O", ... Returns nothing for types not supported
// here (complex, strings, datetimes, structured types).
std::optional<DType> parseDType(std::string_view name);

inline bool isInteger(DType d) {
  return d >= DType::Int8 && d <= DType::UInt64;
}
inline bool isFloating(DType d) {
  return d >= DType::Float16 && d <= DType::Float64;
}
inline bool isNumeric(DType d) {
  return d != DType::Object;
}

// IEEE half -> float (numpy float16).
float halfToFloat(std::uint16_t half);

template <typename T>
constexpr DType dtypeOf();
template <>
constexpr DType dtypeOf<bool>() {
  return DType::Bool;
}
template <>
constexpr DType dtypeOf<std::int8_t>() {
  return DType::Int8;
}
template <>
constexpr DType dtypeOf<std::int16_t>() {
  return DType::Int16;
}
template <>
constexpr DType dtypeOf<std::int32_t>() {
  return DType::Int32;
}
template <>
constexpr DType dtypeOf<std::int64_t>() {
  return DType::Int64;
}
template <>
constexpr DType dtypeOf<std::uint8_t>() {
  return DType::UInt8;
}
template <>
constexpr DType dtypeOf<std::uint16_t>() {
  return DType::UInt16;
}
template <>
constexpr DType dtypeOf<std::uint32_t>() {
  return DType::UInt32;
}
template <>
constexpr DType dtypeOf<std::uint64_t>() {
  return DType::UInt64;
}
template <>
constexpr DType dtypeOf<float>() {
  return DType::Float32;
}
template <>
constexpr DType dtypeOf<double>() {
  return DType::Float64;
}

}  // namespace s4d::py
