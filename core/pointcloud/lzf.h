#pragma once
// LZF (the liblzf byte format used by PCD "binary_compressed"): a tiny LZ77 variant with
// literal runs of up to 32 bytes and back references of up to 264 bytes within 8 KiB.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace s4d {

// Decompresses `in` into exactly `outSize` bytes at `out`. Returns false when the stream is
// corrupt: a reference before the start, a run past either end, or fewer bytes than outSize.
bool lzfDecompress(const std::uint8_t* in, std::size_t inSize, std::uint8_t* out,
                   std::size_t outSize);

// Upper bound of the compressed size of `size` bytes (incompressible data grows by 1/32).
constexpr std::size_t lzfMaxCompressedSize(std::size_t size) {
  return size + size / 32 + 2;
}

// Compresses `in`; never fails (incompressible input becomes literal runs).
std::vector<std::uint8_t> lzfCompress(const std::uint8_t* in, std::size_t size);

}  // namespace s4d
