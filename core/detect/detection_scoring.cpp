#include "core/detect/detection_scoring.h"

#include "core/track/assignment.h"
#include "core/track/box_similarity.h"

namespace s4d::detect {

double DetectionScore::recall() const {
  const long t = truePositives + falseNegatives;
  return t > 0 ? double(truePositives) / double(t) : 0.0;
}

double DetectionScore::precision() const {
  const long t = truePositives + falsePositives;
  return t > 0 ? double(truePositives) / double(t) : 0.0;
}

DetectionScore scoreDetections(const std::vector<Detection>& detections,
                               const std::vector<std::vector<Box2d>>& truth,
                               const DetectionScoringOptions& options) {
  const int frames = static_cast<int>(truth.size());
  std::vector<char> scored(frames, options.frames.empty() ? 1 : 0);
  for (const int f : options.frames)
    if (f >= 0 && f < frames) scored[f] = 1;
  std::vector<std::vector<const Box2d*>> found(frames);
  for (const Detection& d : detections)
    if (d.frame >= 0 && d.frame < frames && scored[d.frame]) found[d.frame].push_back(&d.box);

  DetectionScore score;
  track::AssignmentSolver solver;
  std::vector<double> costs;
  for (int f = 0; f < frames; ++f) {
    if (!scored[f]) continue;
    const int rows = static_cast<int>(truth[f].size());
    const int cols = static_cast<int>(found[f].size());
    long matched = 0;
    if (rows > 0 && cols > 0) {
      costs.assign(std::size_t(rows) * cols, track::kForbidden);
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
          const double iou = track::boxIou(truth[f][r], *found[f][c]);
          if (iou >= options.minIou) costs[std::size_t(r) * cols + c] = 1.0 - iou;
        }
      for (const int c : solver.solve(costs, rows, cols)) matched += c >= 0;
    }
    score.truePositives += matched;
    score.falseNegatives += rows - matched;
    score.falsePositives += cols - matched;
  }
  return score;
}

}  // namespace s4d::detect
