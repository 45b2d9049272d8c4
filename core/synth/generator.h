#pragma once
// The synthetic capture generator: a complete SLOPER4D-layout sequence (FORMATS.md) with
// known ground truth in DIR/ground_truth/ (documented by the README.md written there).
// Deterministic: the same options (seed included) give byte-identical files.

#include <cstdint>
#include <filesystem>
#include <string>

#include "core/base/job.h"
#include "core/synth/synth_options.h"

namespace s4d::synth {

// Bumped whenever the generated data changes for the same options (caches of generated
// sequences, such as the demo's, are keyed by it).
inline constexpr int kGeneratorRevision = 2;

struct SynthSummary {
  std::filesystem::path sequenceDir;
  int lidarFrames = 0;
  int videoFrames = 0;
  int imuFrames = 0;
  std::uint64_t lidarPoints = 0;
  std::uint64_t humanPoints = 0;
  int detections = 0;
  std::uint64_t bytesOnDisk = 0;
  double lidarStartTime = 0;  // LiDAR clock of frame 0 (Unix-like seconds)
  std::string videoEncoder;
};

// Writes the sequence into outDir (created; existing files of the same names are replaced).
// Throws InvalidArgument for bad options, FormatError for an unreadable model file,
// Cancelled when the job is cancelled.
SynthSummary generateCapture(const SynthOptions& options, const std::filesystem::path& outDir,
                             JobContext& job);

// "%.3f" of t with '.' replaced by '_' (the LiDAR frame file stem of FORMATS.md).
std::string lidarFrameStem(double t);
// "%.6f.jpg" of a video time (RGB_frames file_basename).
std::string videoFrameBasename(double t);

}  // namespace s4d::synth
