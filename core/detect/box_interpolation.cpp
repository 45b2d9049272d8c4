#include "core/detect/box_interpolation.h"

#include <algorithm>
#include <map>

#include "core/base/error.h"
#include "core/track/assignment.h"
#include "core/track/box_similarity.h"

namespace s4d::detect {

namespace {

Detection lerp(const Detection& a, const Detection& b, int frame) {
  const double t = double(frame - a.frame) / double(b.frame - a.frame);
  auto mix = [t](double p, double q) { return p + (q - p) * t; };
  Detection d;
  d.frame = frame;
  d.trackId = a.trackId == b.trackId ? a.trackId : -1;
  d.box = {mix(a.box.x1, b.box.x1), mix(a.box.y1, b.box.y1), mix(a.box.x2, b.box.x2),
           mix(a.box.y2, b.box.y2)};
  d.score = mix(a.score, b.score);
  return d;
}

}  // namespace

std::vector<Detection> interpolateBetweenKeyframes(const std::vector<Detection>& detections,
                                                   const std::vector<int>& keyframes,
                                                   const BoxInterpolationOptions& options) {
  if (!std::is_sorted(keyframes.begin(), keyframes.end()) ||
      std::adjacent_find(keyframes.begin(), keyframes.end()) != keyframes.end())
    throw InvalidArgument("interpolateBetweenKeyframes: keyframes must be strictly ascending");
  std::map<int, std::vector<const Detection*>> byFrame;
  for (const int k : keyframes) byFrame[k];
  for (const Detection& d : detections) {
    auto it = byFrame.find(d.frame);
    if (it == byFrame.end())
      throw InvalidArgument("interpolateBetweenKeyframes: detection on frame " +
                            std::to_string(d.frame) + ", which is not a keyframe");
    it->second.push_back(&d);
  }

  std::vector<Detection> out;
  out.reserve(detections.size() * 2);
  track::AssignmentSolver solver;
  std::vector<double> costs;
  for (std::size_t i = 0; i < keyframes.size(); ++i) {
    const auto& here = byFrame[keyframes[i]];
    for (const Detection* d : here) out.push_back(*d);
    if (i + 1 == keyframes.size() || keyframes[i + 1] == keyframes[i] + 1) continue;
    const auto& next = byFrame[keyframes[i + 1]];
    if (here.empty() || next.empty()) continue;
    const int rows = static_cast<int>(here.size()), cols = static_cast<int>(next.size());
    costs.assign(std::size_t(rows) * cols, track::kForbidden);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        const double iou = track::boxIou(here[r]->box, next[c]->box);
        if (iou >= options.minIou && iou > 0) costs[std::size_t(r) * cols + c] = 1.0 - iou;
      }
    const std::vector<int>& match = solver.solve(costs, rows, cols);
    for (int f = keyframes[i] + 1; f < keyframes[i + 1]; ++f)
      for (int r = 0; r < rows; ++r)
        if (match[r] >= 0) out.push_back(lerp(*here[r], *next[match[r]], f));
  }
  return out;
}

}  // namespace s4d::detect
