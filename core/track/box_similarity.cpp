#include "core/track/box_similarity.h"

#include <algorithm>
#include <cmath>

namespace s4d::track {

const double kCocoKeypointSigmas[kCocoJointCount] = {0.026, 0.025, 0.025, 0.035, 0.035, 0.079,
                                                     0.079, 0.072, 0.072, 0.062, 0.062, 0.107,
                                                     0.107, 0.087, 0.087, 0.089, 0.089};

double boxIou(const Box2d& a, const Box2d& b) {
  const double areaA = a.area(), areaB = b.area();
  if (areaA <= 0 || areaB <= 0) return 0.0;
  const double w = std::min(a.x2, b.x2) - std::max(a.x1, b.x1);
  const double h = std::min(a.y2, b.y2) - std::max(a.y1, b.y1);
  if (w <= 0 || h <= 0) return 0.0;
  const double inter = w * h;
  return inter / (areaA + areaB - inter);
}

double keypointSimilarity(const CocoSkeleton& a, const CocoSkeleton& b, double area, double shiftX,
                          double shiftY, const OksOptions& options) {
  if (!(area > 0)) return -1.0;
  double sum = 0;
  int used = 0;
  for (int j = 0; j < kCocoJointCount; ++j) {
    if (!(a[j].confidence >= options.minConfidence) || !(b[j].confidence >= options.minConfidence))
      continue;
    const double dx = a[j].x + shiftX - b[j].x, dy = a[j].y + shiftY - b[j].y;
    const double k = 2.0 * kCocoKeypointSigmas[j];
    const double e = (dx * dx + dy * dy) / (2.0 * area * k * k);
    if (!std::isfinite(e)) continue;
    sum += std::exp(-e);
    ++used;
  }
  if (used < std::max(1, options.minJoints)) return -1.0;
  return sum / used;
}

}  // namespace s4d::track
