#include "core/track/track_navigation.h"

#include <algorithm>
#include <map>
#include <set>

namespace s4d::track {

int trackAtPixel(const std::vector<Detection>& boxes, int frame, double u, double v) {
  int best = -1;
  double bestArea = 0;
  for (const Detection& d : boxes) {
    if (d.frame != frame || d.trackId < 0) continue;
    if (u < d.box.x1 || u > d.box.x2 || v < d.box.y1 || v > d.box.y2) continue;
    if (best < 0 || d.box.area() < bestArea) {
      best = d.trackId;
      bestArea = d.box.area();
    }
  }
  return best;
}

std::optional<int> adjacentTrackEnd(const std::vector<Detection>& boxes, int frame, int direction) {
  std::map<int, std::pair<int, int>> span;  // id -> first, last
  for (const Detection& d : boxes) {
    if (d.trackId < 0) continue;
    auto [it, fresh] = span.try_emplace(d.trackId, d.frame, d.frame);
    it->second.first = std::min(it->second.first, d.frame);
    it->second.second = std::max(it->second.second, d.frame);
  }
  std::set<int> ends;
  for (const auto& [id, s] : span) ends.insert({s.first, s.second});
  if (direction > 0) {
    const auto it = ends.upper_bound(frame);
    if (it != ends.end()) return *it;
  } else {
    const auto it = ends.lower_bound(frame);
    if (it != ends.begin()) return *std::prev(it);
  }
  return std::nullopt;
}

std::vector<PerformerGap> performerGaps(const ProjectTracks& tracks) {
  std::vector<PerformerGap> gaps;
  if (!tracks.performer) return gaps;
  std::set<int> frames;
  for (const Detection& d : tracks.boxes)
    if (d.trackId == *tracks.performer) frames.insert(d.frame);
  if (frames.empty()) return gaps;
  auto marked = [&](int f) { return tracks.states.count({*tracks.performer, f}) > 0; };
  int runStart = -1;
  for (int f = *frames.begin(); f <= *frames.rbegin() + 1; ++f) {
    const bool missing = f <= *frames.rbegin() && !frames.count(f) && !marked(f);
    if (missing && runStart < 0) runStart = f;
    if (!missing && runStart >= 0) {
      gaps.push_back({runStart, f - 1});
      runStart = -1;
    }
  }
  return gaps;
}

}  // namespace s4d::track
