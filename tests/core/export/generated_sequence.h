#pragma once
// One light generated sequence (6 s) shared by every test of the binary, made on first use.
// Tests must not change it: copy it (copySequence) or put projects elsewhere.

#include <filesystem>

#include "core/body/body_model.h"

namespace s4d::test {

const std::filesystem::path& generatedSequence();
// A 10.15 s sequence (203 LiDAR frames, the length of the real GLAMR result in
// testdata/smpl) whose performer walks between the jumps: its pelvis path is not a line, so
// a similarity alignment is defined (the 6 s one only jumps in place).
const std::filesystem::path& walkingSequence();
// A copy of the generated sequence in a fresh folder `parent`/seq001_synth.
std::filesystem::path copySequence(const std::filesystem::path& parent);
// The procedural body model the generator used (built once).
const BodyModel& proceduralModel();

}  // namespace s4d::test
