#pragma once
// The performer's true body over time: the script's pose turned into SMPL parameters in
// world coordinates (Z-up) with the feet on the scene: the vertical translation is solved
// on a 100 Hz grid so that the lowest foot vertex touches the surface under it (plus the
// lift of a jump), then interpolated.

#include <memory>
#include <vector>

#include "core/body/body_model.h"
#include "core/body/lbs.h"
#include "core/synth/performer_script.h"
#include "core/synth/scene.h"

namespace s4d::synth {

struct TrueBodyFrame {
  SmplPose pose{};
  Eigen::Vector3d trans = Eigen::Vector3d::Zero();
};

class PerformerBody {
 public:
  PerformerBody(const BodyModel& model, const std::array<double, 10>& betas,
                const PerformerScript& script, const Scene& scene, int threads);

  // SMPL parameters at a capture time (seconds since the LiDAR start).
  TrueBodyFrame at(double t) const;
  // Posed joints and vertices (world) at a capture time.
  BodyFrame evaluate(double t, bool withVertices = true) const;
  // Vertices at many times at once (pose blend shapes batched: much faster per frame).
  std::vector<VertexMatrix> evaluateVertices(const std::vector<double>& times, int threads) const;
  const Eigen::Vector3d& restPelvis() const { return restPelvis_; }
  const BodyModel& model() const { return model_; }
  const ShapedBody& shaped() const { return shaped_; }
  const std::vector<int>& footVertices() const { return footVertices_; }

 private:
  TrueBodyFrame unsolved(double t) const;  // trans z = -J0.z (pelvis at z = 0)
  const BodyModel& model_;
  const PerformerScript& script_;
  std::array<double, 10> betas_;
  ShapedBody shaped_;
  Eigen::Vector3d restPelvis_;
  std::vector<int> footVertices_;
  std::vector<double> zGrid_;  // solved trans z on the support (no jump lift) at k / kGridRate
  static constexpr double kGridRate = 100.0;
  static constexpr double kStepJump = 0.01;  // metres between grid points: a step, not motion
};

}  // namespace s4d::synth
