#pragma once
// What the track editor asks of a track set besides edits: the track under a clicked pixel,
// the next or previous frame where a track starts or ends (ID switches happen there), and
// the frames inside the performer's track where it has no box and the annotator has not
// marked it outside or occluded.

#include <optional>
#include <vector>

#include "core/model/detection.h"
#include "core/track/project_tracks.h"

namespace s4d::track {

// The track whose box on `frame` contains pixel (u, v); the smallest such box wins (a person
// in front of another). -1 when none.
int trackAtPixel(const std::vector<Detection>& boxes, int frame, double u, double v);

// The nearest frame after (direction > 0) or before `frame` that is the first or last frame
// of some track; nullopt when there is none.
std::optional<int> adjacentTrackEnd(const std::vector<Detection>& boxes, int frame, int direction);

struct PerformerGap {
  int firstFrame = 0, lastFrame = 0;  // inclusive run of frames without a performer box
};
// Runs of frames between the performer track's first and last box without a box and not
// marked outside / occluded (track.state). Empty without a performer mark.
std::vector<PerformerGap> performerGaps(const ProjectTracks& tracks);

}  // namespace s4d::track
