#pragma once
// Track edits as pure functions: each takes a track set and returns the edited copy, or the
// unchanged set with an explanation when the edit would break it (the undoable command
// layer wraps these). Frames are 0-based video frames; ranges are inclusive.

#include <string>
#include <vector>

#include "core/model/detection.h"

namespace s4d::track {

struct TrackEditResult {
  bool applied = false;
  std::string explanation;  // why it was refused, or what it did ("3 boxes moved to 7")
  std::vector<Detection> tracks;
};

enum class ReassignScope { kOneFrame, kFromFrameOn };

// Gives track `id`'s box on `frame` (kOneFrame) or on every frame >= `frame` the ID `newId`.
// Refused when newId already has a box on one of those frames, or nothing would change.
TrackEditResult reassignTrackId(const std::vector<Detection>& tracks, int id, int newId, int frame,
                                ReassignScope scope);

// Moves every box of `otherId` into `keepId`. Refused when both have a box on one frame.
TrackEditResult mergeTracks(const std::vector<Detection>& tracks, int keepId, int otherId);

// Boxes of `id` on frames >= `frame` become track `newId` (-1: the next free ID). Refused
// when that leaves one side empty or newId is in use.
TrackEditResult splitTrack(const std::vector<Detection>& tracks, int id, int frame, int newId = -1);

// Removes the boxes of `id` on frames firstFrame..lastFrame (the whole track by default).
TrackEditResult deleteTrack(const std::vector<Detection>& tracks, int id,
                            int firstFrame = -2147483647 - 1, int lastFrame = 2147483647);

// Fills the frames missing between consecutive boxes ("keyframes") of `id` inside
// firstFrame..lastFrame with linearly interpolated boxes (and skeletons, when both ends
// have one). Gaps longer than maxGap frames are left alone. New boxes get `score`.
TrackEditResult interpolateTrack(const std::vector<Detection>& tracks, int id,
                                 int firstFrame = -2147483647 - 1, int lastFrame = 2147483647,
                                 int maxGap = 1000000, double score = 0.0);

}  // namespace s4d::track
