#pragma once
// A sequence folder opened for review: its layout, per-stream timestamps and summaries,
// and lazy, cached access to the big data (LiDAR frames). Opening reads names and small
// files only; frames are loaded on demand. Thread-safe for concurrent frame loads.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/base/job.h"
#include "core/model/point_cloud.h"
#include "core/model/pose.h"
#include "core/sequence/lidar_timeline.h"
#include "core/sequence/sequence_layout.h"
#include "core/sequence/stream_summary.h"

namespace s4d {

struct SequenceOpenOptions {
  std::size_t frameCacheBytes = 512ull << 20;  // decoded LiDAR frames kept in memory
  // Read the small per-stream files (labels, BVH, detections, video index) to report counts
  // and problems. The GUI and `info` do; a caller that only wants frames can skip it.
  bool summarizeStreams = true;
  // The video summary builds the video's frame index; a caller that opens the video itself
  // (the GUI) turns this off and takes the figures from its own reader.
  bool summarizeVideo = true;
};

class LidarFrameFolder;

class Sequence {
 public:
  // Throws FormatError when the folder cannot be read at all; problems with single
  // streams are reported in summaries() instead, so a partial sequence still opens.
  static std::shared_ptr<Sequence> open(const std::filesystem::path& root,
                                        const SequenceOpenOptions& options = {},
                                        JobContext* job = nullptr);

  const SequenceLayout& layout() const { return layout_; }
  const std::string& name() const { return layout_.name; }

  // The capture's LiDAR frames (the master clock), paired by time (lidar_timeline.h): one per
  // trajectory pose, or per PCD with the frames of a gap put back. A frame whose PCD is
  // missing is a gap: it keeps its index and time, and has no points.
  std::size_t lidarFrameCount() const { return timeline_.size(); }
  const std::vector<double>& lidarTimes() const { return timeline_.times; }
  const LidarTimeline& lidarTimeline() const { return timeline_; }
  bool hasLidarFrame(std::size_t index) const { return timeline_.hasFile(index); }
  // Names of the PCD files no frame took (their time is no pose's, or repeats a file's).
  const std::vector<std::string>& unmatchedLidarFiles() const { return unmatchedNames_; }
  // Why lidar_trajectory.txt, present, could not serve as the frames' clock; empty when it
  // could (or is absent).
  const std::string& trajectoryProblem() const { return trajectoryProblem_; }
  // The frame's PCD; an empty path for a gap. Throws InvalidArgument out of range.
  const std::filesystem::path& lidarFramePath(std::size_t index) const;
  // Loads (or returns the cached) frame; throws FormatError for a bad file or a gap (naming
  // the frame and its time), InvalidArgument out of range.
  std::shared_ptr<const PointCloud> lidarFrame(std::size_t index) const;

  const Trajectory& lidarTrajectory() const { return trajectory_; }

  const std::vector<StreamSummary>& summaries() const { return summaries_; }
  // A JSON object describing every stream (for `info --json`).
  std::string summaryJson() const;
  // Human-readable multi-line summary (for `info`).
  std::string summaryText() const;

 private:
  Sequence() = default;
  void scanLidar();
  void readTrajectory();
  void pairLidar();
  void summarizeOthers(JobContext& job);

  SequenceLayout layout_;
  SequenceOpenOptions options_;
  std::shared_ptr<LidarFrameFolder> lidar_;  // null when the sequence has no frame folder
  LidarTimeline timeline_;
  std::vector<std::string> unmatchedNames_;
  std::string trajectoryProblem_;
  Trajectory trajectory_;
  std::vector<StreamSummary> summaries_;
};

}  // namespace s4d
