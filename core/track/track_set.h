#pragma once
// A track set is the tracker's output: detections with trackId (-1 = untracked), any order.
// Helpers to see it track by track.

#include <map>
#include <vector>

#include "core/model/detection.h"

namespace s4d::track {

struct TrackSpan {
  int id = -1;
  int firstFrame = 0, lastFrame = 0;
  int boxCount = 0;
};

// One span per trackId >= 0, by ascending id.
std::vector<TrackSpan> trackSpans(const std::vector<Detection>& tracks);

// Indices of a track's boxes, by frame (input order within a frame).
std::vector<int> boxesOfTrack(const std::vector<Detection>& tracks, int id);

// All tracks' box indices by frame, keyed by id (one pass over the set).
std::map<int, std::vector<int>> boxesByTrack(const std::vector<Detection>& tracks);

// One more than the largest trackId (1 for a set without tracks).
int nextFreeTrackId(const std::vector<Detection>& tracks);

}  // namespace s4d::track
