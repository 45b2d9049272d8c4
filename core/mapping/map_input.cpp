#include "core/mapping/map_input.h"

#include <cmath>
#include <string>

#include "core/base/error.h"
#include "core/base/log.h"
#include "core/formats/trajectory_io.h"
#include "core/sequence/lidar_timeline.h"
#include "core/sequence/sequence_layout.h"

namespace s4d::mapping {

namespace fs = std::filesystem;

std::vector<fs::path> MapInput::framePaths() const {
  std::vector<fs::path> out(poses.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    if (hasFrame(i)) out[i] = frames->entry(std::size_t(fileOfPose[i])).path;
  return out;
}

std::shared_ptr<const PointCloud> MapInput::worldFrame(std::size_t i) const {
  if (!hasFrame(i)) return nullptr;
  auto frame = frames->frame(std::size_t(fileOfPose[i]));
  Eigen::Isometry3f t;
  if (coordinates == FrameCoordinates::Sensor)
    t = sensorToWorld(i).cast<float>();
  else if (i < corrections.size() && corrections[i])
    t = corrections[i]->cast<float>();
  else
    return frame;
  auto moved = std::make_shared<PointCloud>(*frame);
  for (auto& p : moved->xyz) p = t * p;
  return moved;
}

std::size_t MapInput::useRefinedPoses(const Trajectory& refined) {
  if (refined.size() != poses.size())
    throw InvalidArgument("refined trajectory: " + std::to_string(refined.size()) + " poses for " +
                          std::to_string(poses.size()) + " frames");
  std::size_t changed = 0;
  corrections.resize(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const TimedPose& r = refined[i];
    if (!r.translation.allFinite() || !r.rotation.coeffs().allFinite())
      throw InvalidArgument("refined trajectory: pose " + std::to_string(i) + " is not finite");
    const bool same =
        r.translation == poses[i].translation && r.rotation.coeffs() == poses[i].rotation.coeffs();
    if (same) continue;
    if (coordinates == FrameCoordinates::World)  // composed with an earlier replacement
      corrections[i] = r.isometry() * poses[i].isometry().inverse() *
                       corrections[i].value_or(Eigen::Isometry3d::Identity());
    poses[i].translation = r.translation;
    poses[i].rotation = r.rotation;
    ++changed;
  }
  return changed;
}

MapInput openMapInput(const fs::path& framesDir, const fs::path& trajectoryFile,
                      const MapInputOptions& options) {
  std::error_code ec;
  if (!fs::is_directory(framesDir, ec))
    throw FormatError(framesDir.string(), "no LiDAR frame folder (lidar_frames_rot)");
  if (!fs::is_regular_file(trajectoryFile, ec))
    throw FormatError(trajectoryFile.string(),
                      "missing: the scene map needs the sensor trajectory (lidar_trajectory.txt)");
  MapInput in;
  in.framesDir = framesDir;
  in.trajectoryFile = trajectoryFile;
  in.coordinates = options.coordinates;
  LidarFrameFolderOptions folderOptions;
  folderOptions.cacheBytes = options.cacheBytes;
  in.frames = std::make_unique<LidarFrameFolder>(framesDir, folderOptions);
  in.poses = readSloperTrajectory(trajectoryFile);  // FormatError on NaN / bad lines
  const std::string traj = trajectoryFile.string();
  if (in.frames->empty()) throw FormatError(framesDir.string(), "no .pcd frames");
  if (in.poses.empty()) throw FormatError(traj, "holds no poses");
  for (std::size_t i = 0; i < in.poses.size(); ++i) {
    const TimedPose& p = in.poses[i];
    if (!p.translation.allFinite() || !p.rotation.coeffs().allFinite())
      throw FormatError(traj, "pose " + std::to_string(i) + " is not finite");
    if (i > 0 && !(p.time > in.poses[i - 1].time))
      throw FormatError(traj, "pose " + std::to_string(i) + " at t=" + std::to_string(p.time) +
                                  " is not later than the pose before it");
  }
  std::vector<double> fileTimes;
  for (const auto& e : in.frames->entries()) fileTimes.push_back(e.time);
  LidarTimeline timeline = pairLidarFrames(fileTimes, in.poses);
  if (!timeline.unmatchedFiles.empty())
    throw FormatError(
        framesDir.string(),
        std::to_string(timeline.unmatchedFiles.size()) + " frames match no pose of " + traj +
            " within " + std::to_string(timeline.tolerance) + " s (e.g. " +
            in.frames->entry(timeline.unmatchedFiles.front()).path.filename().string() + ")");
  if (timeline.gaps.size() == timeline.size())
    throw FormatError(framesDir.string(), "no frame matches a pose of " + traj);
  in.fileOfPose = std::move(timeline.fileOfSlot);
  in.gaps = timeline.gaps;
  in.gapText = timeline.gapText();
  if (!in.gaps.empty()) log::warning(framesDir.string(), ": ", in.gapText);
  return in;
}

MapInput openSequenceMapInput(const fs::path& sequenceRoot, const MapInputOptions& options) {
  const SequenceLayout layout = discoverSequence(sequenceRoot);
  const fs::path lidar = sequenceRoot / "lidar_data";
  return openMapInput(
      layout.lidarFramesDir.empty() ? lidar / "lidar_frames_rot" : layout.lidarFramesDir,
      lidar / "lidar_trajectory.txt", options);
}

}  // namespace s4d::mapping
