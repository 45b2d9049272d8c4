#pragma once
// Everything the exporters read from a sequence, loaded once: the folder, its labels, the
// project (when the sequence has one), the current motion, the camera calibration and the
// performer's 2D track.

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/labels/labels.h"
#include "core/model/camera.h"
#include "core/model/detection.h"
#include "core/pipeline/current_motion.h"
#include "core/pipeline/stream_clocks.h"
#include "core/project/project_store.h"
#include "core/sequence/sequence.h"

namespace s4d {

struct ExportInputs {
  std::shared_ptr<Sequence> sequence;
  labels::Labels labels;
  std::unique_ptr<ProjectStore> project;  // null when the sequence has no project file
  std::filesystem::path projectOrigin;    // the project as the user named it (report.json)
  pipeline::CurrentMotion motion;
  // Each stream's clock onto master time (the LiDAR clock): the project's sync, else the
  // dataset_params.json rule (core/pipeline/stream_clocks.h), as the studio's.
  pipeline::StreamClocks clocks;
  // Calibration: the project's calib.intrinsics / calib.extrinsics where set, else the
  // labels' RGB_info. nullopt when neither has a camera.
  std::optional<CameraIntrinsics> camera;
  Eigen::Matrix4d lidarToCamera = Eigen::Matrix4d::Identity();
  // Tracked boxes: the project's track.box items when it has any, else the sequence's MOT
  // file; empty when neither exists. performerTrack: the project's track.performer mark.
  std::vector<Detection> tracks;
  std::string tracksSource;
  std::optional<int> performerTrack;
};

struct ExportInputOptions {
  // Project file; empty = <seq>/<seq>.s4dproj when it exists (it is never created here).
  std::filesystem::path projectFile;
};

// Throws FormatError naming the file when the labels (required) or the project are bad.
ExportInputs loadExportInputs(const std::filesystem::path& sequenceDir,
                              const ExportInputOptions& options = {});

// world -> camera of the LiDAR pose nearest in time to `lidarTime` (FORMATS.md: cam_pose =
// lidar2cam * world2lidar). Uses the labels' first_person lidar_traj, else the sequence's
// trajectory; nullopt when neither has poses.
std::optional<Eigen::Matrix4d> cameraPoseAt(const ExportInputs& in, double lidarTime);

}  // namespace s4d
