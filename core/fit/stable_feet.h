#pragma once
// Which sole sets (heel or toe of either foot) are planted in a motion, for the contact and
// no-slip terms of the joint fit. The IMU's joint noise moves a planted foot about 10 mm per
// frame, so a frame-to-frame speed test misses most planted feet; the noise is correlated
// over a few frames only while a walking foot keeps moving, so the displacement over a
// window of frames separates them much better, and a sole far above the floor is never
// planted.

#include <array>
#include <vector>

#include <Eigen/Core>

namespace s4d::fit {

struct StableFootRule {
  double speed = 0.1;  // m/s: slower (over the window, on one side) is planted
  // Frames of the one-sided displacement: a sole is planted at frame i when it moves slower
  // than `speed` from i-window to i or from i to i+window (one side suffices, so the first
  // and last frames of a stance count). 1 = both frame-to-frame steps must be slow.
  int window = 1;
  // Metres: a sole whose lowest vertex is higher above the floor is not planted (0 = no
  // height test; unknown heights, NaN, pass).
  double maxHeight = 0;
};

// Per frame and sole set: the set's centroid (world) and its lowest vertex's height above the
// floor under it (NaN when unknown).
struct SoleTrack {
  std::vector<double> times;  // seconds, increasing
  std::vector<std::array<Eigen::Vector3d, 4>> centres;
  std::vector<std::array<double, 4>> heights;  // may be empty: no height test
};

// Planted flags of frames [first, last] of `track` (indices into it); frames outside that
// range but inside the track are used as neighbours. Throws InvalidArgument for a bad range,
// mismatched lengths or a window < 1.
std::vector<std::array<bool, 4>> plantedSoles(const SoleTrack& track, int first, int last,
                                              const StableFootRule& rule);

}  // namespace s4d::fit
