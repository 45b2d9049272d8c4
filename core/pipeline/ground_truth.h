#pragma once
// A generated capture's true performer motion, ground_truth/smpl_gt.npz (poses (N,72),
// trans (N,3), betas (10,), lidar_tstamps (N,): one row per LiDAR frame of the capture), read
// once here and paired with frames by time: the LiDAR frames of the sequence (a gap keeps its
// row out) or the rows of the labels (which may cover part of the capture).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/model/smpl_params.h"

namespace s4d {
struct LidarTimeline;
namespace fit {
struct FitInput;
}
}  // namespace s4d

namespace s4d::pipeline {

struct GroundTruthMotion {
  std::string file;
  SmplMotion motion;
  std::vector<double> lidarTimes;  // per row (lidar_tstamps); empty in files without it
};

// FormatError naming the file on missing arrays, wrong shapes or NaNs.
GroundTruthMotion readGroundTruth(const std::filesystem::path& npz);
// SLOPER4D sequence folder -> its ground_truth/smpl_gt.npz (whether or not it exists).
std::filesystem::path groundTruthFile(const std::filesystem::path& sequence);

// Per time: the truth row at that time (within `tolerance`), -1 where none. A file without
// lidar_tstamps pairs by position, and only when it has exactly one row per time.
std::vector<int> truthRowsAt(const GroundTruthMotion& truth, const std::vector<double>& times,
                             double tolerance);
// One truth row per time, or nullopt with the reason in *why when a time has none.
std::optional<SmplMotion> truthAtTimes(const GroundTruthMotion& truth,
                                       const std::vector<double>& times, double tolerance,
                                       std::string* why = nullptr);
// The truth on the fit's frames (the labels rows, by their LiDAR times), as above.
std::optional<SmplMotion> truthOnFitFrames(const GroundTruthMotion& truth,
                                           const fit::FitInput& input, std::string* why = nullptr);

// Per truth row: the LiDAR frame of the timeline at its time (gaps included), -1 where none
// (beyond the frames); row k is frame k when the timeline is empty.
std::vector<std::int64_t> truthFrameIds(const GroundTruthMotion& truth, const LidarTimeline& lidar);

}  // namespace s4d::pipeline
