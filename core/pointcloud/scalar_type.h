#pragma once
// Numeric element types of point-cloud files (PCD TYPE/SIZE, PLY property types) and one
// templated strided conversion loop, so readers dispatch on the type once per channel,
// never once per point.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string_view>

namespace s4d {

enum class ScalarType : std::uint8_t { I8, U8, I16, U16, I32, U32, I64, U64, F32, F64 };

constexpr std::size_t scalarSize(ScalarType t) {
  switch (t) {
    case ScalarType::I8:
    case ScalarType::U8:
      return 1;
    case ScalarType::I16:
    case ScalarType::U16:
      return 2;
    case ScalarType::I32:
    case ScalarType::U32:
    case ScalarType::F32:
      return 4;
    default:
      return 8;
  }
}
constexpr bool isInteger(ScalarType t) {
  return t != ScalarType::F32 && t != ScalarType::F64;
}

// PCD: TYPE letter (I, U, F) and SIZE in bytes. Empty when the pair is not valid.
std::optional<ScalarType> pcdScalarType(char type, std::size_t size);
char pcdTypeLetter(ScalarType t);
// PLY property type names (char/int8, uchar/uint8, ..., double/float64).
std::optional<ScalarType> plyScalarType(std::string_view name);
const char* plyTypeName(ScalarType t);

namespace detail {
template <typename T>
inline T loadScalar(const std::uint8_t* p, bool swap) {
  T v;
  if (!swap) {
    std::memcpy(&v, p, sizeof(T));
    return v;
  }
  std::uint8_t b[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i) b[i] = p[sizeof(T) - 1 - i];
  std::memcpy(&v, b, sizeof(T));
  return v;
}

template <typename In, typename Out>
inline void convertLoop(const std::uint8_t* in, std::size_t inStride, std::size_t n, Out* out,
                        std::size_t outStride, bool swap, double scale) {
  if (scale == 1.0) {
    for (std::size_t i = 0; i < n; ++i, in += inStride, out += outStride)
      *out = static_cast<Out>(loadScalar<In>(in, swap));
  } else {
    for (std::size_t i = 0; i < n; ++i, in += inStride, out += outStride)
      *out = static_cast<Out>(static_cast<double>(loadScalar<In>(in, swap)) * scale);
  }
}
}  // namespace detail

// Reads n values of type `type` starting at `in` (stepping inStride bytes), converts each
// to Out (times `scale` when it is not 1) and stores them at out, out + outStride, ...
// `swap` reverses the byte order (big-endian PLY).
template <typename Out>
void convertStrided(ScalarType type, const std::uint8_t* in, std::size_t inStride, std::size_t n,
                    Out* out, std::size_t outStride, bool swap = false, double scale = 1.0) {
  using detail::convertLoop;
  switch (type) {
    case ScalarType::I8:
      return convertLoop<std::int8_t>(in, inStride, n, out, outStride, swap, scale);
    case ScalarType::U8:
      return convertLoop<std::uint8_t>(in, inStride, n, out, outStride, swap, scale);
    case ScalarType::I16:
      return convertLoop<std::int16_t>(in, inStride, n, out, outStride, swap, scale);
    case ScalarType::U16:
      return convertLoop<std::uint16_t>(in, inStride, n, out, outStride, swap, scale);
    case ScalarType::I32:
      return convertLoop<std::int32_t>(in, inStride, n, out, outStride, swap, scale);
    case ScalarType::U32:
      return convertLoop<std::uint32_t>(in, inStride, n, out, outStride, swap, scale);
    case ScalarType::I64:
      return convertLoop<std::int64_t>(in, inStride, n, out, outStride, swap, scale);
    case ScalarType::U64:
      return convertLoop<std::uint64_t>(in, inStride, n, out, outStride, swap, scale);
    case ScalarType::F32:
      return convertLoop<float>(in, inStride, n, out, outStride, swap, scale);
    case ScalarType::F64:
      return convertLoop<double>(in, inStride, n, out, outStride, swap, scale);
  }
}

// Reads n raw 4-byte words (packed colours stored as float or uint32 keep their bits).
inline void copyWords32(const std::uint8_t* in, std::size_t inStride, std::size_t n,
                        std::uint32_t* out, bool swap = false) {
  for (std::size_t i = 0; i < n; ++i, in += inStride)
    out[i] = detail::loadScalar<std::uint32_t>(in, swap);
}

}  // namespace s4d
