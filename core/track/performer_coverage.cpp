#include "core/track/performer_coverage.h"

#include <map>

#include "core/base/error.h"

namespace s4d::track {

void CoverageOptions::check() const {
  if (minPoints < 1) throw InvalidArgument("CoverageOptions.minPoints must be at least 1");
  if (!(minInsideShare >= 0 && minInsideShare <= 1))
    throw InvalidArgument("CoverageOptions.minInsideShare must be in [0, 1]");
}

std::vector<UncoveredFrame> uncoveredPerformerFrames(const std::vector<CoverageFrame>& frames,
                                                     const ProjectTracks& tracks,
                                                     const CoverageOptions& options) {
  options.check();
  std::vector<UncoveredFrame> out;
  if (!tracks.performer) return out;
  const int performer = *tracks.performer;
  std::map<int, Box2d> boxOf;
  for (const Detection& d : tracks.boxes)
    if (d.trackId == performer) boxOf[d.frame] = d.box;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const CoverageFrame& f = frames[i];
    const int n = static_cast<int>(f.pixels.size());
    if (f.videoFrame < 0 || n < options.minPoints) continue;
    if (tracks.states.count({performer, f.videoFrame})) continue;
    double share = 0;
    if (const auto it = boxOf.find(f.videoFrame); it != boxOf.end()) {
      int inside = 0;
      for (const auto& p : f.pixels)
        inside += p[0] >= it->second.x1 && p[0] <= it->second.x2 && p[1] >= it->second.y1 &&
                  p[1] <= it->second.y2;
      share = double(inside) / n;
    }
    if (share < options.minInsideShare)
      out.push_back({static_cast<int>(i), f.videoFrame, n, share});
  }
  return out;
}

}  // namespace s4d::track
