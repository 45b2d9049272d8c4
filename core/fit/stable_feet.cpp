#include "core/fit/stable_feet.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/base/error.h"

namespace s4d::fit {

std::vector<std::array<bool, 4>> plantedSoles(const SoleTrack& track, int first, int last,
                                              const StableFootRule& rule) {
  const int n = static_cast<int>(track.times.size());
  if (static_cast<int>(track.centres.size()) != n ||
      (!track.heights.empty() && static_cast<int>(track.heights.size()) != n))
    throw InvalidArgument("stable feet: times, centres and heights differ in length");
  if (first < 0 || last >= n || first > last)
    throw InvalidArgument("stable feet: frame range " + std::to_string(first) + ":" +
                          std::to_string(last) + " outside " + std::to_string(n) + " frames");
  if (rule.window < 1) throw InvalidArgument("stable feet: window must be at least 1 frame");
  const double inf = std::numeric_limits<double>::infinity();
  // Speed of set s between frames a < b (infinite when the times do not increase).
  const auto speed = [&](int a, int b, int s) {
    const double dt = track.times[b] - track.times[a];
    if (!(dt > 0)) return inf;
    return (track.centres[b][s] - track.centres[a][s]).norm() / dt;
  };
  std::vector<std::array<bool, 4>> out(last - first + 1);
  for (int i = first; i <= last; ++i) {
    const int back = std::max(0, i - rule.window), ahead = std::min(n - 1, i + rule.window);
    for (int s = 0; s < 4; ++s) {
      bool planted;
      if (rule.window == 1) {
        // Both steps slow (one-sided speeds, never a central difference: at a jump's apex
        // the foot passes the same height on both sides).
        double v = back < i || ahead > i ? 0.0 : inf;
        if (back < i) v = std::max(v, speed(back, i, s));
        if (ahead > i) v = std::max(v, speed(i, ahead, s));
        planted = v < rule.speed;
      } else {
        const double vBack = back < i ? speed(back, i, s) : inf;
        const double vAhead = ahead > i ? speed(i, ahead, s) : inf;
        planted = std::min(vBack, vAhead) < rule.speed;
      }
      if (planted && rule.maxHeight > 0 && !track.heights.empty()) {
        const double h = track.heights[i][s];
        planted = !(h > rule.maxHeight);  // NaN (no floor known) passes
      }
      out[i - first][s] = planted;
    }
  }
  return out;
}

}  // namespace s4d::fit
