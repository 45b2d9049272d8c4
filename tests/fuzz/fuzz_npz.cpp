// numpy .npz (zip, stored or deflated, zip64) and the .npy arrays in it, from a file.
#include "core/npz/npy.h"
#include "core/npz/npz.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = s4d::fuzz::inputFile(data, size, "input.npz");
  s4d::fuzz::refusesOnlyWithFormatError([&] {
    s4d::NpzReader reader(file);
    for (const auto& name : reader.names())
      s4d::fuzz::refusesOnlyWithFormatError([&] { reader.read(name); });
  });
  // The same bytes as a bare .npy.
  s4d::fuzz::refusesOnlyWithFormatError([&] { s4d::readNpy(file); });
  return 0;
}
