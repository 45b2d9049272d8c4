#pragma once
// Evaluation of an estimated motion against a reference motion of the same performer:
//   joints     both motions posed with the body model; the estimate's joints are moved by the
//              trajectory alignment (scale included) before MPJPE (root-relative), PA-MPJPE
//              (per-frame Procrustes) and G-MPJPE (world), in millimetres
//   ATE / RPE  on the pelvis trajectories (joint 0 position, global-orientation rotation),
//              as evo defines them (core/eval/ape.h, rpe.h), in metres
// Frames are paired by LiDAR frame id when both motions have ids, else by index over the
// common prefix (a GLAMR estimate has no ids: its frame i is compared with the reference's
// frame i).

#include <cstdint>
#include <vector>

#include "core/base/job.h"
#include "core/body/body_model.h"
#include "core/eval/ape.h"
#include "core/eval/joint_metrics.h"
#include "core/eval/rpe.h"
#include "core/export/motion_sources.h"

namespace s4d {

struct MotionEvalOptions {
  eval::TrajectoryAlignment alignment = eval::TrajectoryAlignment::None;
  int rpeDelta = 1;  // frames
};

struct MotionEvalResult {
  std::size_t estimateFrames = 0, referenceFrames = 0;
  std::vector<std::int64_t> frameIds;  // per paired frame (the reference's id, or its index)
  eval::BodyErrors body;               // per paired frame errors (mm)
  eval::ErrorStatistics mpjpe, paMpjpe, globalMpjpe;
  eval::ApeResult ate;  // errors per paired frame (m)
  eval::RpeResult rpe;
  eval::Similarity3 alignment;  // applied to the estimate (identity for None)
};

// Indices into (estimate, reference) of the frames compared.
struct FramePairs {
  std::vector<std::size_t> estimate, reference;
};
FramePairs pairMotionFrames(const FramedMotion& estimate, const FramedMotion& reference);

// The pelvis trajectory of a motion (joints[i].row(0), rodrigues(orient)), time = i / fps
// (or i when the motion has no framerate).
Trajectory pelvisTrajectory(const SmplMotion& motion, const std::vector<JointMatrix>& joints);

// Throws InvalidArgument when no frames pair up or fewer than 3 do (no trajectory alignment).
MotionEvalResult evaluateMotion(const BodyModel& model, const FramedMotion& estimate,
                                const FramedMotion& reference, const MotionEvalOptions& options,
                                JobContext* job = nullptr);

}  // namespace s4d
