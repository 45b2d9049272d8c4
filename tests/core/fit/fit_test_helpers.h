#pragma once
// Shared helpers of the fit tests: a procedural body walking on a floor, seen by a LiDAR.

#include <cmath>
#include <memory>
#include <numbers>
#include <optional>

#include "core/body/lbs.h"
#include "core/body/procedural_body.h"
#include "core/body/visibility.h"
#include "core/fit/fit_input.h"
#include "core/fit/floor_height.h"

namespace s4d::fit::testing {

inline std::shared_ptr<const BodyModel> proceduralModel() {
  static const auto model = std::make_shared<const BodyModel>(makeProceduralBodyModel());
  return model;
}

// Upright in the Z-up world (template +Z turns to -Y), soles near z = 0.
inline SmplPose uprightPose() {
  SmplPose p{};
  p[0] = std::numbers::pi / 2;  // template Y-up -> world Z-up
  p[16 * 3 + 2] = -1.2;         // arms down a little (left shoulder about z)
  p[17 * 3 + 2] = 1.2;
  return p;
}

// Truth: n frames at 20 Hz walking along +x at `speed` m/s (rigid T-pose body).
// Human points: the true mesh sampled from a sensor 4 m to the side.
inline FitInput walkingInput(int n, double speed, double pointResolution = 0.01) {
  FitInput in;
  in.model = proceduralModel();
  const ShapedBody shaped = shapeBody(*in.model, in.betas);
  in.frames.resize(n);
  for (int i = 0; i < n; ++i) {
    FitFrame& f = in.frames[i];
    f.time = i * 0.05;
    f.imuPose = uprightPose();
    f.imuTrans = Eigen::Vector3d(speed * f.time, 0, 0.94);
    f.sensorPosition = Eigen::Vector3d(speed * f.time + 1.0, -4.0, 1.8);
    const BodyFrame b = evaluateFrame(*in.model, shaped, f.imuPose, f.imuTrans, true);
    LidarSamplingOptions s;
    s.azimuthResolution = s.elevationResolution = pointResolution;
    for (const auto& p : sampleVisibleSurface(b.vertices, in.model->faces(), f.sensorPosition, s))
      f.humanPoints.push_back(p.point);
  }
  return in;
}

// Joints (24, world) of a pose/trans with the input's model and betas.
inline JointMatrix jointsOf(const FitInput& in, const SmplPose& pose, const Eigen::Vector3d& t) {
  return evaluateFrame(*in.model, shapeBody(*in.model, in.betas), pose, t, false).joints;
}

// The penetration metric before the solid-aware depth: straight down from the floor at(p)
// (FloorHeight's default depth), to compare the two.
class VerticalDepth : public FloorHeight {
 public:
  explicit VerticalDepth(const FloorHeight& f) : f_(f) {}
  std::optional<double> at(const Eigen::Vector3d& p) const override { return f_.at(p); }

 private:
  const FloorHeight& f_;
};

}  // namespace s4d::fit::testing
