#pragma once
// The project's copy of the 2D tracks (annotation_kinds.h): track.box frame items (one box per
// track and video frame), track.state marks (outside / occluded frames) and the
// track.performer mark. Loaded as a track set the pure edits (track_edits.h) work on; the
// stored JSON of every box is kept so an edit that only moves a box keeps its other members.

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/model/detection.h"

namespace s4d {
class ProjectStore;
}

namespace s4d::track {

enum class TrackFrameState { kVisible, kOccluded, kOutside };

// "visible", "occluded", "outside"; parse throws InvalidArgument for other text.
const char* trackFrameStateName(TrackFrameState state);
TrackFrameState parseTrackFrameState(const std::string& name);

struct ProjectTracks {
  std::vector<Detection> boxes;     // by track, then frame
  std::vector<std::string> values;  // stored JSON of boxes[i]
  std::optional<int> performer;     // track.performer
  // (track, frame) -> state, for the frames marked outside or occluded.
  std::map<std::pair<int, int>, TrackFrameState> states;
};

// Throws FormatError naming the project file for an unreadable item (not JSON, box not 4
// finite numbers, keypoints not 17 x [x, y, conf], unknown state).
ProjectTracks loadProjectTracks(ProjectStore& store);

// The track.box value of a detection: box, conf, source and its keypoints when it has them.
std::string trackBoxValue(const Detection& box, const std::string& source);

// The boxes indexed by video frame (size = one past the last frame with a box, at least
// `frameCount`), for overlays and lanes.
std::vector<std::vector<Detection>> boxesByFrame(const std::vector<Detection>& boxes,
                                                 std::size_t frameCount = 0);

}  // namespace s4d::track
