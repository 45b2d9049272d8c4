#include "core/fit/floor_lift.h"

#include <algorithm>

namespace s4d::fit {

double sunkDepth(const SceneIndex& scene, const std::vector<Eigen::Vector3d>& footVertices,
                 const FloorLiftOptions& options) {
  double depth = 0;
  for (const Eigen::Vector3d& p : footVertices) {
    const auto plane = scene.levelPlane(p, options.radius, options.levelBand);
    if (!plane || plane->normal.z() < options.minNormalZ) continue;
    // Raising p by d moves it d * normal.z along the normal.
    const double up = -plane->signedDistance(p) / plane->normal.z();
    if (up > 0 && up <= options.band) depth = std::max(depth, up);
  }
  return depth;
}

std::vector<double> smoothLift(const std::vector<double>& depths, int halfWindow) {
  const int n = static_cast<int>(depths.size());
  const int w = std::max(0, halfWindow);
  // Each frame's maximum covers every frame within w of it, so the mean over the w
  // neighbours of frame i averages values that are all >= depths[i].
  std::vector<double> widened(n), lift(n);
  for (int i = 0; i < n; ++i)
    widened[i] = *std::max_element(depths.begin() + std::max(0, i - w),
                                   depths.begin() + std::min(n, i + w + 1));
  for (int i = 0; i < n; ++i) {
    const int a = std::max(0, i - w), b = std::min(n, i + w + 1);
    double sum = 0;
    for (int k = a; k < b; ++k) sum += widened[k];
    lift[i] = sum / (b - a);
  }
  return lift;
}

}  // namespace s4d::fit
