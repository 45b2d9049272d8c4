#pragma once
// Re-identification hints: when one track ends and another starts soon after near where the
// first would have gone, the two are probably one person. Each candidate join gets a score
// from the position error (the ending track extrapolated with its last velocity), the size
// similarity and the gap length; the list is ranked best first. Nothing is changed: the
// user accepts a hint with mergeTracks().

#include <vector>

#include "core/model/detection.h"

namespace s4d::track {

struct JoinHintOptions {
  int maxGap = 90;             // frames between the end of one track and the start of the next
  int velocityFrames = 10;     // last boxes of the ending track used to fit its velocity
  double positionScale = 0.5;  // position error (in box heights) at which the score is e^-0.5
  double gapScale = 60;        // frames: the gap factor is exp(-(gap - 1) / gapScale)
  double minScore = 0.05;      // weaker hints are dropped
  void check() const;          // throws InvalidArgument
};

struct JoinHint {
  int endingId = -1, startingId = -1;
  int gap = 0;               // frames from the last box of one to the first of the other
  double positionError = 0;  // extrapolated vs actual centre, in box heights
  double sizeRatio = 0;      // smaller / larger box height, 1 = same size
  double score = 0;          // product of the three factors, in (0, 1]
};

std::vector<JoinHint> suggestJoins(const std::vector<Detection>& tracks,
                                   const JoinHintOptions& options = {});

}  // namespace s4d::track
