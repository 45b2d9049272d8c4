#pragma once
// Foot skating and ground penetration of a motion against the scene surfaces, to show that
// the fit improves on the IMU motion:
//  - contact: a foot sole set (heel or toe of either foot) whose lowest vertex is within
//    contactHeight of the local scene plane in two consecutive frames;
//  - skating: mean horizontal speed of the set's centroid over such contact pairs (m/s);
//  - penetration: per frame the deepest foot vertex below the scene plane (m), averaged
//    over frames, and the worst frame.

#include <vector>

#include "core/body/body_model.h"
#include "core/fit/scene_index.h"
#include "core/model/smpl_params.h"

namespace s4d::fit {

struct FootMetricOptions {
  double contactHeight = 0.05;  // metres above the scene plane that count as contact
  double planeRadius = 0.3;     // metres: scene points searched around each foot vertex
};

struct FootMetrics {
  double skatingSpeed = 0;  // m/s, mean over contact pairs
  int contactPairs = 0;
  double penetrationMean = 0;  // m
  double penetrationMax = 0;   // m
  int framesMeasured = 0;      // frames with scene under the feet
};

// `motion` frames with times (seconds); betas from the motion. Throws InvalidArgument when
// poses, trans and times differ in length.
FootMetrics footMetrics(const BodyModel& model, const SmplMotion& motion, const SceneIndex& scene,
                        const FootMetricOptions& options = {});

}  // namespace s4d::fit
