#pragma once
// The fit's starting translation from the LiDAR points. The IMU translation can drift by
// more than the spacing of the legs; started there, the Chamfer term may settle with one
// leg's points on the other leg (seen on the demo's platform, where only the legs are in
// the scan). So each frame's horizontal offset is first measured from centroids: the human
// points' and the IMU body's visible samples' in the same height band (the scan may cut the
// body at any height), then smoothed by a windowed median (the drift is slow, a single
// frame's centroid is not to be trusted).

#include <vector>

#include <Eigen/Core>

#include "core/fit/fit_input.h"
#include "core/fit/frame_geometry.h"

namespace s4d::fit {

struct PointsInitOptions {
  int minPoints = 20;        // fewer human points (or band samples): the frame measures nothing
  double bandMargin = 0.03;  // metres added above and below the points' height range
  int window = 15;           // frames either side in the median
  double maxOffset = 0.5;    // metres: larger horizontal offsets are taken for outliers
};

// Per frame of `g` (input frames first .. first + g.frames.size() - 1) the horizontal
// offset (x, y; z = 0) to add to the IMU translation. Frames with no measurement in their
// window take the nearest measured frame's; no measurement at all: zeros.
std::vector<Eigen::Vector3d> pointsInitOffsets(const FitInput& input, const BodyGeometry& g,
                                               int first, const PointsInitOptions& options = {});

}  // namespace s4d::fit
