#include "core/pointcloud/lzf.h"

#include <cstring>

namespace s4d {
namespace {

constexpr std::size_t kMaxLiteral = 32;         // control byte 0..31 -> 1..32 literals
constexpr std::size_t kMaxOffset = 1u << 13;    // 13-bit distance, stored minus one
constexpr std::size_t kMaxMatch = 7 + 255 + 2;  // 3-bit length, 7 = extended by one byte
constexpr int kHashBits = 14;

inline std::uint32_t hash3(const std::uint8_t* p) {
  const std::uint32_t v = (std::uint32_t(p[0]) << 16) | (std::uint32_t(p[1]) << 8) | p[2];
  return (v * 2654435761u) >> (32 - kHashBits);
}

}  // namespace

bool lzfDecompress(const std::uint8_t* in, std::size_t inSize, std::uint8_t* out,
                   std::size_t outSize) {
  const std::uint8_t* ip = in;
  const std::uint8_t* const inEnd = in + inSize;
  std::uint8_t* op = out;
  std::uint8_t* const outEnd = out + outSize;
  while (ip < inEnd) {
    const std::size_t ctrl = *ip++;
    if (ctrl < kMaxLiteral) {
      const std::size_t run = ctrl + 1;
      if (run > std::size_t(inEnd - ip) || run > std::size_t(outEnd - op)) return false;
      std::memcpy(op, ip, run);
      ip += run;
      op += run;
      continue;
    }
    std::size_t len = ctrl >> 5;
    if (len == 7) {
      if (ip >= inEnd) return false;
      len += *ip++;
    }
    len += 2;
    if (ip >= inEnd) return false;
    const std::size_t distance = ((ctrl & 0x1f) << 8) + *ip++ + 1;
    if (distance > std::size_t(op - out) || len > std::size_t(outEnd - op)) return false;
    const std::uint8_t* ref = op - distance;
    if (distance >= len) {
      std::memcpy(op, ref, len);
      op += len;
    } else {
      // Overlapping copy repeats the last `distance` bytes: must go byte by byte.
      for (std::size_t i = 0; i < len; ++i) *op++ = *ref++;
    }
  }
  return op == outEnd;
}

std::vector<std::uint8_t> lzfCompress(const std::uint8_t* in, std::size_t size) {
  std::vector<std::uint8_t> out(lzfMaxCompressedSize(size));
  std::vector<std::uint32_t> table(std::size_t(1) << kHashBits, 0);  // position + 1, 0 = empty
  std::uint8_t* op = out.data();
  std::size_t literalStart = 0;  // first byte not yet emitted

  auto flushLiterals = [&](std::size_t end) {
    while (literalStart < end) {
      const std::size_t run = std::min(kMaxLiteral, end - literalStart);
      *op++ = static_cast<std::uint8_t>(run - 1);
      std::memcpy(op, in + literalStart, run);
      op += run;
      literalStart += run;
    }
  };

  std::size_t pos = 0;
  while (pos + 2 < size) {
    const std::uint32_t h = hash3(in + pos);
    const std::size_t candidate = table[h];
    table[h] = static_cast<std::uint32_t>(pos + 1);
    if (candidate != 0) {
      const std::size_t ref = candidate - 1;
      const std::size_t distance = pos - ref;
      if (distance <= kMaxOffset && std::memcmp(in + ref, in + pos, 3) == 0) {
        const std::size_t limit = std::min(kMaxMatch, size - pos);
        std::size_t len = 3;
        while (len < limit && in[ref + len] == in[pos + len]) ++len;
        flushLiterals(pos);
        const std::size_t code = len - 2;
        const std::size_t d = distance - 1;
        if (code < 7) {
          *op++ = static_cast<std::uint8_t>((code << 5) | (d >> 8));
        } else {
          *op++ = static_cast<std::uint8_t>((7 << 5) | (d >> 8));
          *op++ = static_cast<std::uint8_t>(code - 7);
        }
        *op++ = static_cast<std::uint8_t>(d & 0xff);
        // Index a couple of positions inside the match so later repeats are found.
        const std::size_t end = pos + len;
        for (std::size_t p = pos + 1; p + 2 < size && p < end && p < pos + 3; ++p)
          table[hash3(in + p)] = static_cast<std::uint32_t>(p + 1);
        pos = end;
        literalStart = pos;
        continue;
      }
    }
    ++pos;
  }
  flushLiterals(size);
  out.resize(static_cast<std::size_t>(op - out.data()));
  return out;
}

}  // namespace s4d
