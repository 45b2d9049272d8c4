#pragma once
// The SLOPER4D label model: <seq>_labels.pkl (see FORMATS.md) as typed structs.
//
// readLabels() checks every known key (FormatError naming the file and the key path);
// writeLabels() writes what the public SLOPER4D loader expects and keeps every key the
// studio does not know, so a round trip drops nothing.

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/model/camera.h"
#include "core/model/detection.h"
#include "core/model/smpl_params.h"
#include "core/pickle/dtype.h"
#include "core/pickle/value.h"

namespace s4d::labels {

using LidarTrajRow = std::array<double, 9>;  // frame_id, x, y, z, qx, qy, qz, qw, t

struct FirstPerson {
  std::vector<LidarTrajRow> lidarTraj;  // lidar_traj (N,9)
  SmplMotion motion;                    // pose (N,72), mocap_trans (N,3), beta, gender
  std::optional<std::vector<SmplPose>> optPose;
  std::optional<std::vector<Eigen::Vector3d>> optTrans;
};

struct SecondPerson {
  SmplMotion motion;                   // pose (N,72), mocap_trans (N,3), beta, gender ('male')
  std::vector<Eigen::Vector3d> trans;  // trans (N,3)
  std::vector<std::vector<Eigen::Vector3f>> pointClouds;  // (n_i,3) each, world coordinates
  std::vector<std::int64_t> pointFrame;                   // LiDAR frame ids, a subset of frame_num
  std::optional<std::vector<SmplPose>> optPose;           // ground truth
  std::optional<std::vector<Eigen::Vector3d>> optTrans;
  std::optional<std::vector<SmplPose>> manualPose;
};

struct RgbInfo {
  CameraIntrinsics camera;  // width, height, fps, intrinsics [fx,fy,cx,cy], dist [5]
  Eigen::Matrix4d lidarToCamera = Eigen::Matrix4d::Identity();
  bool lidarToCameraNested = false;  // the file held it as 1x4x4
};

struct RgbFrames {  // one entry per label (LiDAR) frame: the video frame nearest it
  std::vector<std::string> fileBasename;  // "%.6f.jpg" of the video frame's time (i / fps)
  std::vector<double> lidarTstamps;
  std::vector<std::optional<Box2d>> bbox;  // [] -> nullopt
  std::vector<std::optional<CocoSkeleton>> skel2d;
  std::vector<std::optional<Eigen::Matrix4d>> camPose;  // world -> camera
};

struct Labels {
  std::vector<std::int64_t> frameNum;
  double framerate = 20.0;
  std::int64_t totalFrames = 0;
  FirstPerson firstPerson;
  SecondPerson secondPerson;
  std::optional<RgbInfo> rgbInfo;
  std::optional<RgbFrames> rgbFrames;

  // The file as read: unknown keys (at any level) survive writeLabels. Empty for new labels.
  py::Value original;
  // dtype of each known array as read ("second_person.pose" -> f4), reused when writing;
  // arrays not listed are written as float64.
  std::map<std::string, py::DType> arrayDTypes;
};

// The video frame an RGB_frames file_basename ("%.6f.jpg" of i / fps) names: round(t * fps);
// nullopt for a name that is not a finite, non-negative time.
std::optional<int> videoFrameOfBasename(const std::string& basename, double fps);

// The one validation of a sequence's labels, which readLabels applies, so that every command
// and the studio reach the same verdict: frame_num non-negative and increasing; every
// per-frame array (lidar_traj, pose, mocap_trans, trans, opt_pose, opt_trans, manual_pose of
// both persons) either absent or one row per frame_num entry, the performer's and the LiDAR
// trajectory's finite (the scanning person's body is not checked); every point_frame
// id one of frame_num. Throws FormatError(file, "<key>: <problem>").
void checkLabels(const Labels& labels, const std::string& file);

Labels readLabels(const std::filesystem::path& path);
// Throws InvalidArgument when a per-frame field's length disagrees with the others.
void writeLabels(const std::filesystem::path& path, const Labels& labels);

// Conversions to and from the pickle value (used by the file functions; `file` names
// errors).
Labels labelsFromValue(const py::Value& root, const std::string& file);
py::Value labelsToValue(const Labels& labels);

}  // namespace s4d::labels
