#include "core/track/track_review.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/base/error.h"
#include "core/track/track_set.h"

namespace s4d::track {

void TrackReviewOptions::check() const {
  if (!(fps > 0) || !std::isfinite(fps))
    throw InvalidArgument("TrackReviewOptions: fps must be > 0");
  if (!(maxSpeedHeightsPerSecond > 0)) {
    throw InvalidArgument("TrackReviewOptions: maxSpeedHeightsPerSecond must be > 0");
  }
}

std::vector<TrackReviewItem> reviewTracks(const std::vector<Detection>& tracks,
                                          const TrackReviewOptions& options) {
  options.check();
  std::vector<TrackReviewItem> items;
  char text[200];
  for (const auto& [id, idx] : boxesByTrack(tracks)) {
    std::size_t k = 0;
    bool previousFrameUnique = false;  // after a duplicate, which box to step from is unknown
    while (k < idx.size()) {
      // Boxes of this track on one frame.
      std::size_t end = k;
      while (end < idx.size() && tracks[idx[end]].frame == tracks[idx[k]].frame) ++end;
      const int frame = tracks[idx[k]].frame;
      if (end - k > 1) {
        std::snprintf(text, sizeof text, "track %d has %zu boxes on frame %d", id, end - k, frame);
        items.push_back({TrackIssue::kDuplicateId, id, frame, double(end - k), text});
      } else if (previousFrameUnique) {
        const Detection& a = tracks[idx[k - 1]];
        const Detection& b = tracks[idx[k]];
        const double h = 0.5 * (a.box.height() + b.box.height());
        const double dist = std::hypot(0.5 * (b.box.x1 + b.box.x2 - a.box.x1 - a.box.x2),
                                       0.5 * (b.box.y1 + b.box.y2 - a.box.y1 - a.box.y2));
        const double seconds = (b.frame - a.frame) / options.fps;
        const double speed = h > 0 ? dist / h / seconds : 0.0;
        if (speed > options.maxSpeedHeightsPerSecond) {
          std::snprintf(text, sizeof text,
                        "track %d jumps %.0f px (%.1f box heights per second) from frame %d to %d",
                        id, dist, speed, a.frame, b.frame);
          items.push_back({TrackIssue::kJump, id, frame, speed, text});
        }
      }
      previousFrameUnique = end - k == 1;
      k = end;
    }
  }
  std::stable_sort(items.begin(), items.end(),
                   [](const TrackReviewItem& a, const TrackReviewItem& b) {
                     return a.frame != b.frame ? a.frame < b.frame : a.trackId < b.trackId;
                   });
  return items;
}

}  // namespace s4d::track
