// PCD (ascii, binary, binary_compressed) from memory.
#include "core/pointcloud/pcd.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  s4d::fuzz::refusesOnlyWithFormatError([&] { s4d::decodePcd("fuzz.pcd", data, size); });
  return 0;
}
