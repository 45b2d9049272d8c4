// PLY (ascii, binary little/big endian) from memory, with faces.
#include <array>
#include <vector>

#include "core/pointcloud/ply.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::array<std::uint32_t, 3>> faces;
  s4d::fuzz::refusesOnlyWithFormatError([&] { s4d::decodePly("fuzz.ply", data, size, &faces); });
  s4d::fuzz::refusesOnlyWithFormatError([&] { s4d::decodePly("fuzz.ply", data, size, nullptr); });
  return 0;
}
