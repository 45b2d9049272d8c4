#pragma once
// One light generated capture per test binary (generating takes a few seconds).

#include <filesystem>

#include "core/base/job.h"
#include "core/synth/generator.h"
#include "cached_capture.h"
#include "test_support.h"

namespace s4d::mapping::test {

inline const std::filesystem::path& lightSequence() {
  static s4d::test::TempDir dir("mapping_seq");
  static const bool generated = [] {
    s4d::test::generateCaptureCached(synth::lightSynthOptions(10), dir.path());
    return true;
  }();
  (void)generated;
  return dir.path();
}

}  // namespace s4d::mapping::test
