#pragma once
// Recall and precision of detections against true boxes at an IoU threshold (PASCAL VOC
// style: one-to-one matches per frame, each true box found at most once).

#include <vector>

#include "core/model/detection.h"

namespace s4d::detect {

struct DetectionScore {
  long truePositives = 0;
  long falsePositives = 0;
  long falseNegatives = 0;
  double recall() const;     // TP / (TP + FN); 0 when there is no true box
  double precision() const;  // TP / (TP + FP); 0 when there is no detection
};

struct DetectionScoringOptions {
  double minIou = 0.5;
  // Frames to score; empty = every frame of `truth`. Detections on other frames are ignored.
  std::vector<int> frames;
};

// truth[f] = the true boxes of frame f (empty vector: nobody visible). Detections on frames
// outside truth are ignored. Matching maximises the number of pairs with IoU >= minIou,
// then their total IoU.
DetectionScore scoreDetections(const std::vector<Detection>& detections,
                               const std::vector<std::vector<Box2d>>& truth,
                               const DetectionScoringOptions& options = {});

}  // namespace s4d::detect
