#include "generated_sequence.h"

#include <memory>

#include "core/body/procedural_body.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "cached_capture.h"
#include "test_support.h"

namespace s4d::test {

const std::filesystem::path& generatedSequence() {
  static std::unique_ptr<TempDir> dir;
  static std::filesystem::path seq;
  if (!dir) {
    dir = std::make_unique<TempDir>("export-seq");
    seq = dir->path() / "seq001_synth";
    test::generateCaptureCached(synth::lightSynthOptions(6), seq);
  }
  return seq;
}

const std::filesystem::path& walkingSequence() {
  static std::unique_ptr<TempDir> dir;
  static std::filesystem::path seq;
  if (!dir) {
    dir = std::make_unique<TempDir>("export-walk");
    seq = dir->path() / "seq002_walk";
    test::generateCaptureCached(synth::lightSynthOptions(10.15), seq);
  }
  return seq;
}

std::filesystem::path copySequence(const std::filesystem::path& parent) {
  const auto to = parent / "seq001_synth";
  std::filesystem::copy(generatedSequence(), to, std::filesystem::copy_options::recursive);
  return to;
}

const BodyModel& proceduralModel() {
  static const BodyModel model = makeProceduralBodyModel();
  return model;
}

}  // namespace s4d::test
