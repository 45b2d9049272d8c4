#pragma once
// Projection of world geometry into a video frame for overlays: the camera pose of a LiDAR
// frame (FORMATS.md: cam_pose = lidar2cam * world2lidar), points coloured by depth, and the
// guard that keeps the distortion polynomial from folding far-off points into the image.

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/model/camera.h"
#include "core/model/pose.h"
#include "core/overlay/overlay_primitives.h"

namespace s4d::overlay {

// world -> camera (OpenCV axes) for the LiDAR pose of a frame (p_world = R p_lidar + t).
Eigen::Isometry3d worldToCamera(const TimedPose& lidarPose, const Eigen::Matrix4d& lidarToCamera);

// Projects with distortion, but only points whose undistorted ray lies inside the image's
// field of view widened by `fovMargin`: outside it the OpenCV polynomial is not monotonic
// and would place points behind the lens border onto the picture.
class OverlayCamera {
 public:
  OverlayCamera(const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& worldToCamera,
                double fovMargin = 1.2);
  const CameraIntrinsics& intrinsics() const { return k_; }
  const Eigen::Isometry3d& pose() const { return worldToCamera_; }
  // Pixel and depth (z in camera coordinates), or nothing (behind, or outside the view).
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& world,
                                         double* depth = nullptr) const;
  bool insideImage(const Eigen::Vector2d& pixel) const;

 private:
  CameraIntrinsics k_;
  Eigen::Isometry3d worldToCamera_;
  double maxTan2_ = 0;  // squared tangent of the widened half field of view (diagonal)
};

struct DepthColourOptions {
  double nearDepth = 1.0;  // metres: red
  double farDepth = 25.0;  // metres: blue
};
// A rainbow ramp from red (near) through yellow, green and cyan to blue (far).
Rgb depthColour(double depth, const DepthColourOptions& options = {});

struct PointOverlayOptions {
  DepthColourOptions colours;
  std::size_t maxPoints = 60000;   // more are thinned by a stride (a frame is about 30k)
  std::optional<Rgb> fixedColour;  // one colour instead of depth colours
};

// Points that land inside the image.
std::vector<ColouredPoint> projectPoints(const OverlayCamera& camera,
                                         const std::vector<Eigen::Vector3f>& worldPoints,
                                         const PointOverlayOptions& options = {});

}  // namespace s4d::overlay
