#pragma once
// The check "the performer's track is missing where the LiDAR sees the performer": on a
// frame whose performer points, projected into the video frame, are many enough, most of
// them should fall in the performer's box. Frames the annotator marked outside or occluded
// (track.state) are not flagged. The projection is the caller's (core/overlay).

#include <array>
#include <vector>

#include "core/track/project_tracks.h"

namespace s4d::track {

struct CoverageFrame {
  int videoFrame = -1;
  std::vector<std::array<double, 2>> pixels;  // the performer's points, projected
};

struct CoverageOptions {
  int minPoints = 10;           // fewer projected points: the LiDAR hardly sees the performer
  double minInsideShare = 0.5;  // share of them the performer's box must hold
  void check() const;           // throws InvalidArgument
};

struct UncoveredFrame {
  int index = 0;  // into the frames given
  int videoFrame = -1;
  int points = 0;
  double insideShare = 0;  // 0 when the performer has no box on that frame
};

// Empty without a performer mark (nothing to compare with).
std::vector<UncoveredFrame> uncoveredPerformerFrames(const std::vector<CoverageFrame>& frames,
                                                     const ProjectTracks& tracks,
                                                     const CoverageOptions& options = {});

}  // namespace s4d::track
