#pragma once
// The inputs of the scene map and the trajectory check: a sequence's LiDAR frame folder and
// its sensor trajectory, paired by time (lidar_timeline.h): one entry per pose, with the PCD
// whose name matches its time, or none (a gap in the capture). Frames stream through the
// folder's bounded cache; nothing holds them all.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "core/model/point_cloud.h"
#include "core/model/pose.h"
#include "core/pointcloud/lidar_frame_folder.h"

namespace s4d::mapping {

// SLOPER4D's lidar_frames_rot are already in world coordinates (FORMATS.md); raw sensor
// sweeps are in the sensor frame and are moved by their pose first.
enum class FrameCoordinates { World, Sensor };

struct MapInputOptions {
  FrameCoordinates coordinates = FrameCoordinates::World;
  std::size_t cacheBytes = std::size_t(64) << 20;  // frames kept decoded (streaming)
};

struct MapInput {
  std::filesystem::path framesDir;
  std::filesystem::path trajectoryFile;
  FrameCoordinates coordinates = FrameCoordinates::World;
  std::unique_ptr<LidarFrameFolder> frames;
  Trajectory poses;                        // poses[i] = sensor -> world of frame i
  std::vector<std::ptrdiff_t> fileOfPose;  // per pose: index into `frames`, -1 for a gap
  std::vector<std::size_t> gaps;           // poses without a frame file, ascending
  std::string gapText;                     // "2 gaps: frame 57 (t=...), ..." or empty
  // Per frame, for World frames whose pose was replaced (useRefinedPoses): new * old^-1,
  // which moves the stored points onto the new pose. Empty or nullopt: as stored.
  std::vector<std::optional<Eigen::Isometry3d>> corrections;

  std::size_t size() const { return poses.size(); }
  bool hasFrame(std::size_t i) const { return i < fileOfPose.size() && fileOfPose[i] >= 0; }
  // Per pose: its frame's PCD, empty for a gap (for the segmenter).
  std::vector<std::filesystem::path> framePaths() const;
  Eigen::Isometry3d sensorToWorld(std::size_t i) const { return poses.at(i).isometry(); }
  // Frame i in world coordinates (the cached cloud itself when it already is and its pose
  // was not replaced); null for a gap.
  std::shared_ptr<const PointCloud> worldFrame(std::size_t i) const;
  // Takes `refined` (the file's poses with the accepted refinements, refined_trajectory.h)
  // as the trajectory: frames whose pose changed are moved onto it. Returns how many
  // changed. Throws InvalidArgument when the lengths differ or a pose is not finite.
  std::size_t useRefinedPoses(const Trajectory& refined);
};

// Pairs a frame folder with a trajectory file by time. A pose without a frame is a gap (kept,
// listed, logged). Throws FormatError naming the file when the folder or the trajectory is
// missing or unreadable, when no frame matches a pose, when a frame's time matches no pose
// (a mismatch time cannot resolve), or when a pose is not finite.
MapInput openMapInput(const std::filesystem::path& framesDir,
                      const std::filesystem::path& trajectoryFile,
                      const MapInputOptions& options = {});
// The same for a SLOPER4D sequence folder: the frames discoverSequence finds
// (lidar_data/lidar_frames_rot/, else the timed PCDs in lidar_data/) + lidar_trajectory.txt.
MapInput openSequenceMapInput(const std::filesystem::path& sequenceRoot,
                              const MapInputOptions& options = {});

}  // namespace s4d::mapping
