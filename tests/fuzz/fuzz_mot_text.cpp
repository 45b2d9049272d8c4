// MOTChallenge text (gt.txt / results) from a file.
#include "core/formats/mot_text.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = s4d::fuzz::inputFile(data, size, "input.txt");
  s4d::fuzz::refusesOnlyWithFormatError([&] { s4d::readMotRecords(file); });
  return 0;
}
