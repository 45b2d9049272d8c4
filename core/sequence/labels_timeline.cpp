#include "core/sequence/labels_timeline.h"

#include <cmath>

#include "core/base/error.h"
#include "core/labels/labels.h"
#include "core/sequence/sequence.h"

namespace s4d {

void requireLabelsOnTimeline(const labels::Labels& labels, const std::string& labelsFile,
                             const LidarTimeline& timeline) {
  if (timeline.size() == 0) return;  // no LiDAR frames to pair with: nothing to check against
  const auto& traj = labels.firstPerson.lidarTraj;
  for (std::size_t k = 0; k < labels.frameNum.size(); ++k) {
    const std::int64_t f = labels.frameNum[k];
    if (f < 0 || std::size_t(f) >= timeline.size())
      throw FormatError(labelsFile, "frame_num: row " + std::to_string(k) + " names LiDAR frame " +
                                        std::to_string(f) + ", but the capture has " +
                                        std::to_string(timeline.size()) + " frames");
    if (k >= traj.size()) continue;
    const double t = traj[k][8], frameTime = timeline.times[std::size_t(f)];
    if (std::abs(t - frameTime) > timeline.tolerance)
      throw FormatError(labelsFile, "first_person.lidar_traj: row " + std::to_string(k) +
                                        " (frame_num " + std::to_string(f) +
                                        ") is at t=" + frameTimeText(t) + ", but LiDAR frame " +
                                        std::to_string(f) + " is at t=" + frameTimeText(frameTime) +
                                        ": the labels were made for other frames");
  }
}

void requireLidarPairing(const Sequence& sequence) {
  const SequenceLayout& layout = sequence.layout();
  if (!sequence.trajectoryProblem().empty())
    throw FormatError(layout.lidarTrajectory.string(), sequence.trajectoryProblem());
  if (!layout.lidarFramesDir.empty() &&
      sequence.lidarTimeline().size() == sequence.lidarTimeline().gaps.size())
    throw FormatError(layout.lidarFramesDir.string(), "holds no PCD frames");
  const LidarTimeline& t = sequence.lidarTimeline();
  if (t.unmatchedFiles.empty()) return;
  throw FormatError(
      layout.lidarFramesDir.string(),
      std::to_string(t.unmatchedFiles.size()) + " PCD files match no LiDAR frame " +
          (sequence.lidarTrajectory().empty() ? "(a time repeated)" : "of lidar_trajectory.txt") +
          " within " + frameTimeText(t.tolerance) + " s, e.g. " +
          sequence.unmatchedLidarFiles().front());
}

}  // namespace s4d
