#pragma once
// The performer's points in every LiDAR frame of a sequence. Frames are streamed from their
// files one at a time (none is kept); a frame without a file (a gap in the capture) is skipped
// and listed, and every other frame keeps its id. The body is predicted in each frame from the
// previous valid segment's centroid, moved by the IMU motion since then (labels second_person
// mocap_trans), so a lost performer is followed by the IMU; before the first valid segment from
// the IMU alone (plus imuOffset).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/base/job.h"
#include "core/points/human_points_io.h"
#include "core/points/human_segmentation.h"

#include <filesystem>

namespace s4d {
namespace labels {
struct Labels;
}
}  // namespace s4d

namespace s4d::points {

// Per LiDAR frame (the capture's frame id, lidar_timeline.h): where the IMU puts the performer and
// where the sensor is. Either may be missing for a frame.
struct SegmentationGuide {
  std::vector<std::optional<Eigen::Vector3d>> imuPosition;  // mocap_trans (SMPL trans)
  std::vector<std::optional<Eigen::Vector3d>> sensorPosition;
};

// From the label file: row k of second_person mocap_trans and first_person lidar_traj belongs
// to LiDAR frame frame_num[k]. Rows that name a frame outside [0, frameCount) are skipped.
SegmentationGuide guideFromLabels(const labels::Labels& labels, std::size_t frameCount);

struct SequenceSegmentationOptions {
  HumanSegmentationOptions frame;
  // The SMPL translation is about the pelvis minus J0 (rest pose); this is added to it before
  // the first valid segment teaches the real offset (metres, world).
  Eigen::Vector3d imuOffset = Eigen::Vector3d::Zero();
  // Where the performer is in the first frame when known (a click); overrides the IMU there.
  std::optional<Eigen::Vector3d> initialPosition;
  // Scale the cluster tolerance with the range from the sensor (needs sensor positions).
  bool rangeScaledTolerance = true;
  // Frames of the sequence to segment: [first, last] (last < 0 = to the end).
  std::int64_t firstFrame = 0;
  std::int64_t lastFrame = -1;
  void check() const;  // throws InvalidArgument
};

enum class PredictionSource { Tracked, Imu, Initial, None };
const char* predictionSourceName(PredictionSource s);

struct SegmentedFrame {
  std::int64_t frameId = 0;
  std::string pcd;
  HumanSegment segment;
  Eigen::Vector3d predicted = Eigen::Vector3d::Zero();
  PredictionSource source = PredictionSource::None;
  std::size_t framePoints = 0;
};

struct SequenceSegmentation {
  std::vector<SegmentedFrame> frames;
  std::size_t validFrames = 0;
  std::size_t totalIndices = 0;
  std::vector<std::int64_t> gaps;  // frames of the range without a file (not in `frames`)
  std::vector<HumanPointsFrame> asFileFrames() const;  // for writeHumanPoints
};

// framePaths[i] is the PCD of LiDAR frame i, empty for a gap. Throws InvalidArgument for bad
// options, FormatError for an unreadable frame, Cancelled.
SequenceSegmentation segmentSequence(const std::vector<std::filesystem::path>& framePaths,
                                     const SegmentationGuide& guide,
                                     const SequenceSegmentationOptions& options, JobContext& job);

}  // namespace s4d::points
