#include "core/overlay/overlay_projection.h"

#include <algorithm>
#include <cmath>

namespace s4d::overlay {

Eigen::Isometry3d worldToCamera(const TimedPose& lidarPose, const Eigen::Matrix4d& lidarToCamera) {
  Eigen::Isometry3d l2c(lidarToCamera);
  return l2c * lidarPose.isometry().inverse();
}

OverlayCamera::OverlayCamera(const CameraIntrinsics& k, const Eigen::Isometry3d& pose,
                             double margin)
    : k_(k), worldToCamera_(pose) {
  // The image corners' rays without distortion bound the view; the margin lets a box or bone
  // leave the picture a little without being cut where it crosses the border.
  const double tx = std::max(k.cx, k.width - k.cx) / k.fx;
  const double ty = std::max(k.cy, k.height - k.cy) / k.fy;
  maxTan2_ = (tx * tx + ty * ty) * margin * margin;
}

std::optional<Eigen::Vector2d> OverlayCamera::project(const Eigen::Vector3d& world,
                                                      double* depth) const {
  const Eigen::Vector3d pc = worldToCamera_ * world;
  if (!(pc.z() > 1e-6)) return std::nullopt;
  const double x = pc.x() / pc.z(), y = pc.y() / pc.z();
  if (x * x + y * y > maxTan2_) return std::nullopt;
  if (depth) *depth = pc.z();
  return projectCameraPoint(k_, pc);
}

bool OverlayCamera::insideImage(const Eigen::Vector2d& p) const {
  return p.x() >= 0 && p.y() >= 0 && p.x() < k_.width && p.y() < k_.height;
}

Rgb depthColour(double depth, const DepthColourOptions& o) {
  const double span = std::max(1e-6, o.farDepth - o.nearDepth);
  const double t = std::clamp((depth - o.nearDepth) / span, 0.0, 1.0) * 4.0;  // 4 ramps
  const int seg = std::min(3, static_cast<int>(t));
  const double f = t - seg;
  double r = 0, g = 0, b = 0;
  switch (seg) {
    case 0:
      r = 1, g = f, b = 0;
      break;  // red -> yellow
    case 1:
      r = 1 - f, g = 1, b = 0;
      break;  // yellow -> green
    case 2:
      r = 0, g = 1, b = f;
      break;  // green -> cyan
    default:
      r = 0, g = 1 - f, b = 1;
      break;  // cyan -> blue
  }
  auto byte = [](double x) { return static_cast<std::uint8_t>(std::lround(255 * x)); };
  return {byte(r), byte(g), byte(b)};
}

std::vector<ColouredPoint> projectPoints(const OverlayCamera& camera,
                                         const std::vector<Eigen::Vector3f>& points,
                                         const PointOverlayOptions& o) {
  std::vector<ColouredPoint> out;
  if (points.empty() || !camera.intrinsics().valid()) return out;
  const std::size_t stride =
      o.maxPoints == 0 ? 1
                       : std::max<std::size_t>(1, (points.size() + o.maxPoints - 1) / o.maxPoints);
  out.reserve(points.size() / stride / 2);
  for (std::size_t i = 0; i < points.size(); i += stride) {
    const Eigen::Vector3f& p = points[i];
    if (!p.allFinite()) continue;
    double depth = 0;
    const auto px = camera.project(p.cast<double>(), &depth);
    if (!px || !camera.insideImage(*px)) continue;
    out.push_back(
        {px->cast<float>(), o.fixedColour ? *o.fixedColour : depthColour(depth, o.colours)});
  }
  return out;
}

}  // namespace s4d::overlay
