#pragma once
// Checks on a track set that point the user at likely mistakes: the same ID twice on one
// frame, and jumps in position too fast for a person at the video's frame rate.

#include <string>
#include <vector>

#include "core/model/detection.h"

namespace s4d::track {

struct TrackReviewOptions {
  double fps = 30.0;
  // Centre speed, in box heights per second, above which a step is a jump (a sprinter
  // covers about 5 body heights per second).
  double maxSpeedHeightsPerSecond = 6.0;
  void check() const;  // throws InvalidArgument
};

enum class TrackIssue { kDuplicateId, kJump };

struct TrackReviewItem {
  TrackIssue issue = TrackIssue::kDuplicateId;
  int trackId = -1;
  int frame = 0;     // the frame of the duplicate, or the frame landed on by the jump
  double value = 0;  // boxes with that ID on the frame, or the speed in heights per second
  std::string message;
};

// Items by frame, then track.
std::vector<TrackReviewItem> reviewTracks(const std::vector<Detection>& tracks,
                                          const TrackReviewOptions& options = {});

}  // namespace s4d::track
