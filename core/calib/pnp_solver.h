#pragma once
// Camera extrinsics (lidar2cam) from hand-picked 2D-3D correspondences: a pixel in a video
// frame and the world point (scene map) it shows. PnP gives the frame's world -> camera pose
// (cam_pose); with the frame's LiDAR pose from the trajectory, lidar2cam = cam_pose *
// lidar2world (FORMATS.md: cam_pose = lidar2cam * world2lidar). A RANSAC EPnP start is
// refined by Levenberg-Marquardt with the camera's distortion model; every pair gets its
// residual and an outlier flag. Degenerate input is refused with a message, never answered
// with an identity.

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/base/error.h"
#include "core/model/camera.h"

namespace s4d::calib {

struct Correspondence {
  Eigen::Vector2d pixel;  // u v, distorted image pixels
  Eigen::Vector3d world;  // x y z, world coordinates (metres)
};

// Degenerate or unusable correspondences (too few, collinear, NaN, all behind the camera).
class DegenerateInput : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
};

struct PnpOptions {
  int minPairs = 6;
  bool useRansac = true;           // RANSAC EPnP start; otherwise EPnP on all pairs
  double ransacThresholdPx = 8.0;  // inlier threshold of the RANSAC start
  int ransacIterations = 1000;
  double ransacConfidence = 0.999;
  double outlierThresholdPx = 5.0;  // pairs above this after the solve are flagged
  // Spread needed in the second direction, relative to the first (singular values of the
  // centred points): below it the points are taken as collinear.
  double collinearityTolerance = 1e-3;
  void check() const;  // throws InvalidArgument
};

struct PnpResidual {
  Eigen::Vector2d projected = Eigen::Vector2d::Zero();  // where the solved pose puts the point
  double errorPx = 0;  // |projected - pixel|; infinity when the point ends behind the camera
  bool outlier = false;
};

struct PnpResult {
  Eigen::Isometry3d worldToCamera = Eigen::Isometry3d::Identity();  // cam_pose
  Eigen::Isometry3d lidarToCamera = Eigen::Isometry3d::Identity();  // lidar2cam
  std::vector<PnpResidual> residuals;                               // one per pair, in input order
  int inlierCount = 0;
  double inlierRmsPx = 0;  // RMS of the inliers' errors
};

// Solves cam_pose from the pairs, then lidar2cam = cam_pose * lidarToWorld (the frame's
// pose from the trajectory: p_world = lidarToWorld * p_lidar). Throws DegenerateInput for
// unusable pairs and InvalidArgument for invalid intrinsics or options.
PnpResult solveLidarToCamera(const std::vector<Correspondence>& pairs,
                             const CameraIntrinsics& camera, const Eigen::Isometry3d& lidarToWorld,
                             const PnpOptions& options = {});

// Pairs file: one pair per line "u v x y z" (whitespace separated), '#' starts a comment,
// blank lines ignored. Throws FormatError("<file>: line N: ...") for bad lines.
std::vector<Correspondence> readCorrespondences(const std::filesystem::path& path);
void writeCorrespondences(const std::filesystem::path& path,
                          const std::vector<Correspondence>& pairs);

// Rotation angle (degrees) and translation distance between two poses, for reports.
double rotationErrorDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
double translationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

}  // namespace s4d::calib
