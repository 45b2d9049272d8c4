#include "core/detect/box_nms.h"

#include <algorithm>

#include "core/track/box_similarity.h"

namespace s4d::detect {

namespace {
double intersection(const Box2d& a, const Box2d& b) {
  const double w = std::min(a.x2, b.x2) - std::max(a.x1, b.x1);
  const double h = std::min(a.y2, b.y2) - std::max(a.y1, b.y1);
  return w > 0 && h > 0 ? w * h : 0.0;
}
}  // namespace

std::vector<Detection> suppressNonMaxima(std::vector<Detection> detections, double iouThreshold,
                                         double maxContained) {
  std::erase_if(detections, [](const Detection& d) { return !(d.box.area() > 0); });
  std::stable_sort(detections.begin(), detections.end(),
                   [](const Detection& a, const Detection& b) { return a.score > b.score; });
  std::vector<Detection> kept;
  kept.reserve(detections.size());
  for (const Detection& d : detections) {
    const bool overlaps = std::any_of(kept.begin(), kept.end(), [&](const Detection& k) {
      return track::boxIou(k.box, d.box) > iouThreshold ||
             (maxContained < 1 && intersection(k.box, d.box) > maxContained * d.box.area());
    });
    if (!overlaps) kept.push_back(d);
  }
  return kept;
}

}  // namespace s4d::detect
