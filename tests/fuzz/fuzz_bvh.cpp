// BVH motion capture text from memory, then one pose per frame of what was read.
#include <string_view>

#include "core/formats/bvh.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  s4d::fuzz::refusesOnlyWithFormatError([&] {
    const s4d::BvhMotion motion = s4d::parseBvh(text, "fuzz.bvh");
    s4d::BvhPose pose;
    for (int f = 0; f < motion.frameCount && f < 8; ++f) s4d::computeBvhPose(motion, f, pose);
  });
  return 0;
}
