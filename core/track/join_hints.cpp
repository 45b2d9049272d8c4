#include "core/track/join_hints.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/base/error.h"
#include "core/track/track_set.h"

namespace s4d::track {

void JoinHintOptions::check() const {
  auto fail = [](const std::string& what) { throw InvalidArgument("JoinHintOptions: " + what); };
  if (maxGap < 1) fail("maxGap must be at least 1");
  if (velocityFrames < 1) fail("velocityFrames must be at least 1");
  if (!(positionScale > 0) || !std::isfinite(positionScale)) fail("positionScale must be > 0");
  if (!(gapScale > 0) || !std::isfinite(gapScale)) fail("gapScale must be > 0");
  if (!(minScore >= 0 && minScore <= 1)) fail("minScore must be in [0, 1]");
}

namespace {

struct TrackEnds {
  int id;
  int firstFrame, lastFrame;
  double firstCx, firstCy, firstHeight;
  double lastCx, lastCy, lastHeight;
  double vx = 0, vy = 0;  // pixels per frame at the end
};

double cx(const Detection& d) {
  return 0.5 * (d.box.x1 + d.box.x2);
}
double cy(const Detection& d) {
  return 0.5 * (d.box.y1 + d.box.y2);
}

}  // namespace

std::vector<JoinHint> suggestJoins(const std::vector<Detection>& tracks,
                                   const JoinHintOptions& options) {
  options.check();
  std::vector<TrackEnds> ends;
  for (const auto& [id, idx] : boxesByTrack(tracks)) {
    const Detection& first = tracks[idx.front()];
    const Detection& last = tracks[idx.back()];
    TrackEnds e{id,       first.frame, last.frame,       cx(first), cy(first), first.box.height(),
                cx(last), cy(last),    last.box.height()};
    // Least-squares slope of the centre over the last boxes.
    const std::size_t n = std::min<std::size_t>(idx.size(), options.velocityFrames);
    if (n >= 2) {
      double mf = 0, mx = 0, my = 0;
      for (std::size_t k = idx.size() - n; k < idx.size(); ++k) {
        mf += tracks[idx[k]].frame;
        mx += cx(tracks[idx[k]]);
        my += cy(tracks[idx[k]]);
      }
      mf /= n;
      mx /= n;
      my /= n;
      double sff = 0, sfx = 0, sfy = 0;
      for (std::size_t k = idx.size() - n; k < idx.size(); ++k) {
        const double df = tracks[idx[k]].frame - mf;
        sff += df * df;
        sfx += df * (cx(tracks[idx[k]]) - mx);
        sfy += df * (cy(tracks[idx[k]]) - my);
      }
      if (sff > 0) {
        e.vx = sfx / sff;
        e.vy = sfy / sff;
      }
    }
    ends.push_back(e);
  }

  std::vector<JoinHint> hints;
  for (const TrackEnds& a : ends) {
    if (!(a.lastHeight > 0)) continue;
    for (const TrackEnds& b : ends) {
      const int gap = b.firstFrame - a.lastFrame;
      if (a.id == b.id || gap < 1 || gap > options.maxGap || !(b.firstHeight > 0)) continue;
      const double px = a.lastCx + a.vx * gap, py = a.lastCy + a.vy * gap;
      JoinHint h;
      h.endingId = a.id;
      h.startingId = b.id;
      h.gap = gap;
      h.positionError = std::hypot(px - b.firstCx, py - b.firstCy) / a.lastHeight;
      h.sizeRatio = std::min(a.lastHeight, b.firstHeight) / std::max(a.lastHeight, b.firstHeight);
      const double z = h.positionError / options.positionScale;
      h.score = std::exp(-0.5 * z * z) * h.sizeRatio * std::exp(-(gap - 1) / options.gapScale);
      if (h.score >= options.minScore && std::isfinite(h.score)) hints.push_back(h);
    }
  }
  std::stable_sort(hints.begin(), hints.end(),
                   [](const JoinHint& x, const JoinHint& y) { return x.score > y.score; });
  return hints;
}

}  // namespace s4d::track
