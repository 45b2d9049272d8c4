#pragma once
// Precision and recall of segmented human points against true indices (the generator's
// ground_truth/human_points.json), per frame and micro-averaged over frames.

#include <cstdint>
#include <vector>

#include "core/points/human_points_io.h"

namespace s4d::points {

struct HumanPointsFrameScore {
  std::int64_t frameId = 0;
  std::size_t truePositives = 0, falsePositives = 0, falseNegatives = 0;
  double precision = 1, recall = 1;  // 1 when there is nothing to find or nothing found
};

struct HumanPointsScore {
  std::size_t frames = 0;  // frames present in both
  std::size_t truePositives = 0, falsePositives = 0, falseNegatives = 0;
  double precision = 1, recall = 1;  // micro-averaged: sums over all frames
  std::vector<HumanPointsFrameScore> perFrame;
};

struct HumanPointsScoreOptions {
  // Invalid frames count as "nothing found" (what a consumer of valid frames gets); false
  // scores their indices as they are.
  bool invalidFramesAreEmpty = true;
};

// Frames are matched by frame_id; frames only on one side are skipped. Added points are not
// scored (they have no index).
HumanPointsScore scoreHumanPoints(const std::vector<HumanPointsFrame>& result,
                                  const std::vector<HumanPointsFrame>& truth,
                                  const HumanPointsScoreOptions& options = {});

// The `count` frames of lowest F1 (most wrong points first on ties), worst first.
std::vector<HumanPointsFrameScore> worstFrames(const HumanPointsScore& score, std::size_t count);

}  // namespace s4d::points
