#include "core/track/track_edits.h"

#include <algorithm>
#include <set>

#include "core/track/track_set.h"

namespace s4d::track {
namespace {

TrackEditResult refuse(const std::vector<Detection>& tracks, std::string why) {
  return {false, std::move(why), tracks};
}

std::set<int> framesOf(const std::vector<Detection>& tracks, int id) {
  std::set<int> frames;
  for (const Detection& d : tracks) {
    if (d.trackId == id) frames.insert(d.frame);
  }
  return frames;
}

// "frames 10-12, 40" style list, capped so messages stay short.
std::string describeFrames(const std::vector<int>& frames) {
  std::string s;
  std::size_t i = 0, runs = 0;
  while (i < frames.size() && runs < 5) {
    std::size_t j = i;
    while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
    if (!s.empty()) s += ", ";
    s += std::to_string(frames[i]);
    if (j > i) s += "-" + std::to_string(frames[j]);
    i = j + 1;
    ++runs;
  }
  if (i < frames.size()) s += ", ...";
  return s;
}

}  // namespace

TrackEditResult reassignTrackId(const std::vector<Detection>& tracks, int id, int newId, int frame,
                                ReassignScope scope) {
  if (newId < 0) return refuse(tracks, "the new ID must not be negative");
  if (newId == id) return refuse(tracks, "the track already has ID " + std::to_string(id));
  auto inScope = [&](const Detection& d) {
    return d.trackId == id &&
           (scope == ReassignScope::kOneFrame ? d.frame == frame : d.frame >= frame);
  };
  const std::set<int> taken = framesOf(tracks, newId);
  std::vector<int> clashes;
  int moved = 0;
  for (const Detection& d : tracks) {
    if (!inScope(d)) continue;
    ++moved;
    if (taken.count(d.frame)) clashes.push_back(d.frame);
  }
  if (moved == 0) {
    return refuse(tracks, "track " + std::to_string(id) + " has no box on " +
                              (scope == ReassignScope::kOneFrame ? "frame " : "or after frame ") +
                              std::to_string(frame));
  }
  if (!clashes.empty()) {
    return refuse(tracks, "track " + std::to_string(newId) + " already has a box on frames " +
                              describeFrames(clashes));
  }
  TrackEditResult r{true,
                    std::to_string(moved) + " boxes of track " + std::to_string(id) +
                        " now belong to track " + std::to_string(newId),
                    tracks};
  for (Detection& d : r.tracks) {
    if (inScope(d)) d.trackId = newId;
  }
  return r;
}

TrackEditResult mergeTracks(const std::vector<Detection>& tracks, int keepId, int otherId) {
  if (keepId == otherId) return refuse(tracks, "a track cannot be merged with itself");
  const std::set<int> keep = framesOf(tracks, keepId), other = framesOf(tracks, otherId);
  if (keep.empty() || other.empty()) {
    return refuse(tracks,
                  "track " + std::to_string(keep.empty() ? keepId : otherId) + " has no boxes");
  }
  std::vector<int> both;
  std::set_intersection(keep.begin(), keep.end(), other.begin(), other.end(),
                        std::back_inserter(both));
  if (!both.empty()) {
    return refuse(tracks, "tracks " + std::to_string(keepId) + " and " + std::to_string(otherId) +
                              " overlap in time: both have a box on frames " +
                              describeFrames(both) + " (split one of them first)");
  }
  TrackEditResult r{true,
                    "track " + std::to_string(otherId) + " (" + std::to_string(other.size()) +
                        " boxes) merged into track " + std::to_string(keepId),
                    tracks};
  for (Detection& d : r.tracks) {
    if (d.trackId == otherId) d.trackId = keepId;
  }
  return r;
}

TrackEditResult splitTrack(const std::vector<Detection>& tracks, int id, int frame, int newId) {
  if (newId < 0) newId = nextFreeTrackId(tracks);
  if (newId == id) return refuse(tracks, "the new track needs another ID");
  if (!framesOf(tracks, newId).empty()) {
    return refuse(tracks, "ID " + std::to_string(newId) + " is already used");
  }
  int before = 0, after = 0;
  for (const Detection& d : tracks) {
    if (d.trackId == id) (d.frame < frame ? before : after)++;
  }
  if (before == 0 || after == 0) {
    return refuse(tracks, "track " + std::to_string(id) + " has no boxes " +
                              (before == 0 ? "before" : "on or after") + " frame " +
                              std::to_string(frame) + ": nothing to split");
  }
  TrackEditResult r{true,
                    "track " + std::to_string(id) + " split at frame " + std::to_string(frame) +
                        ": " + std::to_string(after) + " boxes now belong to track " +
                        std::to_string(newId),
                    tracks};
  for (Detection& d : r.tracks) {
    if (d.trackId == id && d.frame >= frame) d.trackId = newId;
  }
  return r;
}

TrackEditResult deleteTrack(const std::vector<Detection>& tracks, int id, int firstFrame,
                            int lastFrame) {
  if (firstFrame > lastFrame) return refuse(tracks, "the frame range is empty");
  TrackEditResult r{true, {}, {}};
  r.tracks.reserve(tracks.size());
  int removed = 0;
  for (const Detection& d : tracks) {
    if (d.trackId == id && d.frame >= firstFrame && d.frame <= lastFrame) {
      ++removed;
    } else {
      r.tracks.push_back(d);
    }
  }
  if (removed == 0) {
    return refuse(tracks, "track " + std::to_string(id) + " has no boxes in that range");
  }
  r.explanation = std::to_string(removed) + " boxes of track " + std::to_string(id) + " deleted";
  return r;
}

TrackEditResult interpolateTrack(const std::vector<Detection>& tracks, int id, int firstFrame,
                                 int lastFrame, int maxGap, double score) {
  const std::vector<int> keys = boxesOfTrack(tracks, id);
  if (keys.empty()) return refuse(tracks, "track " + std::to_string(id) + " has no boxes");
  TrackEditResult r{true, {}, tracks};
  int added = 0;
  for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
    const Detection& a = tracks[keys[k]];
    const Detection& b = tracks[keys[k + 1]];
    const int gap = b.frame - a.frame;
    if (gap <= 1 || gap - 1 > maxGap) continue;
    for (int f = a.frame + 1; f < b.frame; ++f) {
      if (f < firstFrame || f > lastFrame) continue;
      const double t = double(f - a.frame) / gap;
      auto mix = [t](double x, double y) { return x + t * (y - x); };
      Detection d;
      d.frame = f;
      d.trackId = id;
      d.score = score;
      d.box = {mix(a.box.x1, b.box.x1), mix(a.box.y1, b.box.y1), mix(a.box.x2, b.box.x2),
               mix(a.box.y2, b.box.y2)};
      if (a.hasKeypoints && b.hasKeypoints) {
        d.hasKeypoints = true;
        for (int j = 0; j < kCocoJointCount; ++j) {
          d.keypoints[j] = {mix(a.keypoints[j].x, b.keypoints[j].x),
                            mix(a.keypoints[j].y, b.keypoints[j].y),
                            std::min(a.keypoints[j].confidence, b.keypoints[j].confidence)};
        }
      }
      r.tracks.push_back(d);
      ++added;
    }
  }
  if (added == 0) {
    return refuse(tracks, "track " + std::to_string(id) + " has no gap to fill in that range");
  }
  r.explanation = std::to_string(added) + " boxes interpolated on track " + std::to_string(id);
  return r;
}

}  // namespace s4d::track
