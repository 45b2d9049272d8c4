#pragma once
// The inputs of the scene map and the trajectory check: a sequence's LiDAR frame folder and
// its sensor trajectory, paired frame by frame (one pose per frame, in time order). Frames
// stream through the folder's bounded cache; nothing holds them all.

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
  // A pose and its frame must agree in time within this (both are "%.3f" seconds).
  double maxTimeMismatch = 0.02;
  std::size_t cacheBytes = std::size_t(64) << 20;  // frames kept decoded (streaming)
};

struct MapInput {
  std::filesystem::path framesDir;
  std::filesystem::path trajectoryFile;
  FrameCoordinates coordinates = FrameCoordinates::World;
  std::unique_ptr<LidarFrameFolder> frames;
  Trajectory poses;  // poses[i] = sensor -> world of frame i
  // Per frame, for World frames whose pose was replaced (useRefinedPoses): new * old^-1,
  // which moves the stored points onto the new pose. Empty or nullopt: as stored.
  std::vector<std::optional<Eigen::Isometry3d>> corrections;

  std::size_t size() const { return poses.size(); }
  Eigen::Isometry3d sensorToWorld(std::size_t i) const { return poses.at(i).isometry(); }
  // Frame i in world coordinates (the cached cloud itself when it already is and its pose
  // was not replaced).
  std::shared_ptr<const PointCloud> worldFrame(std::size_t i) const;
  // Takes `refined` (the file's poses with the accepted refinements, refined_trajectory.h)
  // as the trajectory: frames whose pose changed are moved onto it. Returns how many
  // changed. Throws InvalidArgument when the lengths differ or a pose is not finite.
  std::size_t useRefinedPoses(const Trajectory& refined);
};

// Pairs a frame folder with a trajectory file. Throws FormatError naming the file when the
// folder or the trajectory is missing or unreadable, when the counts differ, when a pose's
// time does not match its frame's, or when a pose is not finite.
MapInput openMapInput(const std::filesystem::path& framesDir,
                      const std::filesystem::path& trajectoryFile,
                      const MapInputOptions& options = {});
// The same for a SLOPER4D sequence folder: the frames discoverSequence finds
// (lidar_data/lidar_frames_rot/, else the timed PCDs in lidar_data/) + lidar_trajectory.txt.
MapInput openSequenceMapInput(const std::filesystem::path& sequenceRoot,
                              const MapInputOptions& options = {});

}  // namespace s4d::mapping
