#pragma once
// Pinhole camera with OpenCV's 5-coefficient distortion, and projection of world points.

#include <array>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace s4d {

struct CameraIntrinsics {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 5> dist{0, 0, 0, 0, 0};  // k1, k2, p1, p2, k3 (OpenCV order)
  double fps = 0;

  bool valid() const { return width > 0 && height > 0 && fx > 0 && fy > 0; }
};

// Projects a point given in camera coordinates (OpenCV axes: x right, y down, z forward).
// Returns nothing when the point is behind the camera (z <= 1e-6).
inline std::optional<Eigen::Vector2d> projectCameraPoint(const CameraIntrinsics& k,
                                                         const Eigen::Vector3d& pc) {
  if (pc.z() <= 1e-6) return std::nullopt;
  const double x = pc.x() / pc.z(), y = pc.y() / pc.z();
  const double r2 = x * x + y * y;
  const double radial = 1 + k.dist[0] * r2 + k.dist[1] * r2 * r2 + k.dist[4] * r2 * r2 * r2;
  const double xd = x * radial + 2 * k.dist[2] * x * y + k.dist[3] * (r2 + 2 * x * x);
  const double yd = y * radial + k.dist[2] * (r2 + 2 * y * y) + 2 * k.dist[3] * x * y;
  return Eigen::Vector2d(k.fx * xd + k.cx, k.fy * yd + k.cy);
}

// world -> camera (cam_pose of FORMATS.md) then projection.
inline std::optional<Eigen::Vector2d> projectWorldPoint(const CameraIntrinsics& k,
                                                        const Eigen::Isometry3d& worldToCamera,
                                                        const Eigen::Vector3d& pw) {
  return projectCameraPoint(k, worldToCamera * pw);
}

}  // namespace s4d
