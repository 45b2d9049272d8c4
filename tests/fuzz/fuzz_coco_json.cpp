// COCO keypoint ground truth and detection results (JSON) from a file.
#include "core/formats/coco_json.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = s4d::fuzz::inputFile(data, size, "input.json");
  s4d::fuzz::refusesOnlyWithFormatError([&] { s4d::readCocoKeypoints(file); });
  s4d::fuzz::refusesOnlyWithFormatError([&] { s4d::readCocoResults(file); });
  return 0;
}
