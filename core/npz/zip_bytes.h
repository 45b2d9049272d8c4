#pragma once
// Little-endian field access for zip records.

#include <cstdint>
#include <string>

namespace s4d::zip {

inline constexpr std::uint32_t kLocalHeaderSig = 0x04034b50;
inline constexpr std::uint32_t kCentralHeaderSig = 0x02014b50;
inline constexpr std::uint32_t kEndSig = 0x06054b50;
inline constexpr std::uint32_t kZip64EndSig = 0x06064b50;
inline constexpr std::uint32_t kZip64LocatorSig = 0x07064b50;
inline constexpr std::uint16_t kZip64ExtraId = 0x0001;
inline constexpr std::uint32_t k32Max = 0xffffffffu;
inline constexpr std::uint16_t k16Max = 0xffffu;

inline std::uint64_t get(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
inline std::uint16_t get16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(get(p, 2));
}
inline std::uint32_t get32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(get(p, 4));
}
inline std::uint64_t get64(const std::uint8_t* p) {
  return get(p, 8);
}

inline void put(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out += static_cast<char>((v >> (8 * i)) & 0xff);
}
inline void put16(std::string& out, std::uint64_t v) {
  put(out, v, 2);
}
inline void put32(std::string& out, std::uint64_t v) {
  put(out, v, 4);
}
inline void put64(std::string& out, std::uint64_t v) {
  put(out, v, 8);
}

}  // namespace s4d::zip
