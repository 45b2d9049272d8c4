#pragma once
// Body-pose errors between a predicted and a ground-truth body, in millimetres when the
// inputs are metres (unitScale = 1000), as the HPE literature computes them:
//   MPJPE     mean joint distance after subtracting each body's root joint (the pelvis)
//   PA-MPJPE  mean joint distance after a per-frame similarity Procrustes alignment of the
//             prediction onto the ground truth (Umeyama, reflections excluded)
//   G-MPJPE   mean joint distance in world coordinates (no alignment)
//   PVE       mean vertex distance after subtracting each body's root joint
//   accel     mean over joints of || a_pred - a_gt ||, a_t = x_{t-1} - 2 x_t + x_{t+1}
//             (per frame^2), on root-relative joints by default

#include <vector>

#include <Eigen/Core>

#include "core/body/body_model.h"
#include "core/eval/umeyama.h"
#include "core/model/smpl_params.h"

namespace s4d::eval {

struct JointMetricOptions {
  int rootJoint = 0;          // SMPL pelvis
  double unitScale = 1000.0;  // metres -> millimetres
  bool accelRootRelative = true;
};

// One frame. Points are rows (N x 3); both sets must have the same row count.
// Throw InvalidArgument on mismatched shapes or a root index out of range.
double mpjpeFrame(const Eigen::Ref<const PointRows>& predicted,
                  const Eigen::Ref<const PointRows>& truth, const JointMetricOptions& o = {});
double paMpjpeFrame(const Eigen::Ref<const PointRows>& predicted,
                    const Eigen::Ref<const PointRows>& truth, const JointMetricOptions& o = {});
double globalMpjpeFrame(const Eigen::Ref<const PointRows>& predicted,
                        const Eigen::Ref<const PointRows>& truth, const JointMetricOptions& o = {});
// Vertices relative to the given root positions (the bodies' root joints).
double pveFrame(const Eigen::Ref<const PointRows>& predictedVertices,
                const Eigen::Ref<const PointRows>& truthVertices,
                const Eigen::Vector3d& predictedRoot, const Eigen::Vector3d& truthRoot,
                const JointMetricOptions& o = {});

// Per-frame errors of a sequence and their means (accel has N - 2 entries; its mean is 0
// with fewer than 3 frames). pve is empty when no vertices were given.
struct BodyErrors {
  std::vector<double> mpjpe, paMpjpe, globalMpjpe, pve, accel;
  double meanMpjpe = 0, meanPaMpjpe = 0, meanGlobalMpjpe = 0, meanPve = 0, meanAccel = 0;
};

// Joints per frame (24 SMPL joints, or any count common to all frames).
BodyErrors compareJointSequences(const std::vector<JointMatrix>& predicted,
                                 const std::vector<JointMatrix>& truth,
                                 const JointMetricOptions& o = {},
                                 const std::vector<VertexMatrix>* predictedVertices = nullptr,
                                 const std::vector<VertexMatrix>* truthVertices = nullptr);

// Poses both motions with `model` (in chunks, so N meshes are never held) and compares
// them. withVertices = false skips PVE (much cheaper). Motions must have equal lengths.
BodyErrors compareMotions(const BodyModel& model, const SmplMotion& predicted,
                          const SmplMotion& truth, bool withVertices,
                          const JointMetricOptions& o = {});

}  // namespace s4d::eval
