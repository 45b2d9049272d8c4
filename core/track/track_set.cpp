#include "core/track/track_set.h"

#include <algorithm>

namespace s4d::track {

std::map<int, std::vector<int>> boxesByTrack(const std::vector<Detection>& tracks) {
  std::map<int, std::vector<int>> byId;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    if (tracks[i].trackId >= 0) byId[tracks[i].trackId].push_back(int(i));
  }
  for (auto& [id, idx] : byId) {
    std::stable_sort(idx.begin(), idx.end(),
                     [&](int a, int b) { return tracks[a].frame < tracks[b].frame; });
  }
  return byId;
}

std::vector<TrackSpan> trackSpans(const std::vector<Detection>& tracks) {
  std::map<int, TrackSpan> spans;
  for (const Detection& d : tracks) {
    if (d.trackId < 0) continue;
    auto [it, fresh] = spans.try_emplace(d.trackId, TrackSpan{d.trackId, d.frame, d.frame, 0});
    TrackSpan& s = it->second;
    s.firstFrame = std::min(s.firstFrame, d.frame);
    s.lastFrame = std::max(s.lastFrame, d.frame);
    ++s.boxCount;
  }
  std::vector<TrackSpan> out;
  out.reserve(spans.size());
  for (const auto& [id, s] : spans) out.push_back(s);
  return out;
}

std::vector<int> boxesOfTrack(const std::vector<Detection>& tracks, int id) {
  std::vector<int> idx;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    if (tracks[i].trackId == id) idx.push_back(int(i));
  }
  std::stable_sort(idx.begin(), idx.end(),
                   [&](int a, int b) { return tracks[a].frame < tracks[b].frame; });
  return idx;
}

int nextFreeTrackId(const std::vector<Detection>& tracks) {
  int maxId = 0;
  for (const Detection& d : tracks) maxId = std::max(maxId, d.trackId);
  return maxId + 1;
}

}  // namespace s4d::track
