#pragma once
// Foot skating and ground penetration of a motion against the scene map, the way the
// scene-aware motion literature measures them (so the true motion reads about zero):
//  - height of a foot vertex: above (+) or below (-) the floor under it (floor_height.h:
//    from the scene map's points or from a scene mesh);
//  - contact: a sole set (heel or toe of either foot) is in contact over a frame pair when,
//    in a contact reference motion (the ground truth, or the IMU motion on real data, or
//    the motion itself), its lowest vertex is within contactHeight of the surface in both
//    frames and its centroid moves horizontally slower than stillSpeed;
//  - skating: the mean horizontal speed of the measured motion's sole centroid over those
//    contact pairs, and the share of them sliding faster than slideSpeed;
//  - penetration: per frame the deepest foot vertex inside the scene's solid (0 when none
//    is; FloorHeight::depth: to the nearest surface on a mesh, straight down on the map),
//    averaged over frames; the worst frame; the share of frames deeper than
//    penetrationDepth.

#include <vector>

#include "core/body/body_model.h"
#include "core/fit/floor_height.h"
#include "core/model/smpl_params.h"

namespace s4d::fit {

struct FootMetricOptions {
  double contactHeight = 0.05;     // metres above the surface that count as contact
  double stillSpeed = 0.1;         // m/s: a reference sole slower than this is planted
  double slideSpeed = 0.2;         // m/s: a planted sole faster than this slides
  double penetrationDepth = 0.02;  // metres: a frame deeper than this penetrates
};

struct FootMetrics {
  double skatingSpeed = 0;     // m/s, mean over contact pairs
  double skatingPerFrame = 0;  // metres per frame pair, mean over contact pairs
  double slidingFraction = 0;  // share of contact pairs faster than slideSpeed
  int contactPairs = 0;
  double penetrationMean = 0;      // m, mean over measured frames
  double penetrationMax = 0;       // m
  double penetratingFraction = 0;  // share of measured frames deeper than penetrationDepth
  int framesMeasured = 0;          // frames with a floor under some foot vertex
};

// `motion` frames with times (seconds); betas from the motion. `contactReference` (same
// frame count; its own betas; null = `motion` itself) decides which sole sets are planted.
// Throws InvalidArgument when poses, trans and times differ in length or the reference has
// another frame count.
FootMetrics footMetrics(const BodyModel& model, const SmplMotion& motion, const FloorHeight& floor,
                        const FootMetricOptions& options = {},
                        const SmplMotion* contactReference = nullptr);

}  // namespace s4d::fit
