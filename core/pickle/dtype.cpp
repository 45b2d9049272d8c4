#include "core/pickle/dtype.h"

#include <cstring>
#include <string>

namespace s4d::py {

std::size_t itemSize(DType dtype) {
  switch (dtype) {
    case DType::Bool:
    case DType::Int8:
    case DType::UInt8:
      return 1;
    case DType::Int16:
    case DType::UInt16:
    case DType::Float16:
      return 2;
    case DType::Int32:
    case DType::UInt32:
    case DType::Float32:
      return 4;
    case DType::Int64:
    case DType::UInt64:
    case DType::Float64:
    case DType::Object:
      return 8;
  }
  return 1;
}

std::string_view dtypeName(DType dtype) {
  switch (dtype) {
    case DType::Bool:
      return "b1";
    case DType::Int8:
      return "i1";
    case DType::Int16:
      return "i2";
    case DType::Int32:
      return "i4";
    case DType::Int64:
      return "i8";
    case DType::UInt8:
      return "u1";
    case DType::UInt16:
      return "u2";
    case DType::UInt32:
      return "u4";
    case DType::UInt64:
      return "u8";
    case DType::Float16:
      return "f2";
    case DType::Float32:
      return "f4";
    case DType::Float64:
      return "f8";
    case DType::Object:
      return "O8";
  }
  return "?";
}

std::optional<DType> parseDType(std::string_view name) {
  // A leading byte-order mark is handled by the caller through the dtype state; accept it.
  if (!name.empty() && (name[0] == '<' || name[0] == '>' || name[0] == '=' || name[0] == '|'))
    name.remove_prefix(1);
  struct Alias {
    const char* text;
    DType dtype;
  };
  static constexpr Alias kAliases[] = {
      {"b1", DType::Bool},       {"?", DType::Bool},          {"bool", DType::Bool},
      {"i1", DType::Int8},       {"b", DType::Int8},          {"int8", DType::Int8},
      {"i2", DType::Int16},      {"h", DType::Int16},         {"int16", DType::Int16},
      {"i4", DType::Int32},      {"i", DType::Int32},         {"int32", DType::Int32},
      {"i8", DType::Int64},      {"l", DType::Int64},         {"q", DType::Int64},
      {"int64", DType::Int64},   {"u1", DType::UInt8},        {"B", DType::UInt8},
      {"uint8", DType::UInt8},   {"u2", DType::UInt16},       {"H", DType::UInt16},
      {"uint16", DType::UInt16}, {"u4", DType::UInt32},       {"I", DType::UInt32},
      {"uint32", DType::UInt32}, {"u8", DType::UInt64},       {"L", DType::UInt64},
      {"Q", DType::UInt64},      {"uint64", DType::UInt64},   {"f2", DType::Float16},
      {"e", DType::Float16},     {"float16", DType::Float16}, {"f4", DType::Float32},
      {"f", DType::Float32},     {"float32", DType::Float32}, {"f8", DType::Float64},
      {"d", DType::Float64},     {"float64", DType::Float64}, {"O8", DType::Object},
      {"O", DType::Object},      {"object", DType::Object},
  };
  for (const auto& a : kAliases)
    if (name == a.text) return a.dtype;
  return std::nullopt;
}

float halfToFloat(std::uint16_t h) {
  const std::uint32_t sign = static_cast<std::uint32_t>(h & 0x8000u) << 16;
  std::uint32_t exponent = (h >> 10) & 0x1fu;
  std::uint32_t mantissa = h & 0x3ffu;
  std::uint32_t bits;
  if (exponent == 0x1f) {
    bits = sign | 0x7f800000u | (mantissa << 13);  // inf / nan
  } else if (exponent != 0) {
    bits = sign | ((exponent + 112) << 23) | (mantissa << 13);
  } else if (mantissa == 0) {
    bits = sign;
  } else {
    // Subnormal half: normalise into a float.
    exponent = 113;
    while ((mantissa & 0x400u) == 0) {
      mantissa <<= 1;
      --exponent;
    }
    mantissa &= 0x3ffu;
    bits = sign | (exponent << 23) | (mantissa << 13);
  }
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

}  // namespace s4d::py
