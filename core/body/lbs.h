#pragma once
// SMPL forward kinematics and linear blend skinning.
//
//   v_shaped = v_template + shapedirs * betas,  J = J_regressor * v_shaped
//   v_posed  = v_shaped + posedirs * [(R_j - I) for j = 1..23]
//   G_0 = [R_0 | J_0],  G_j = G_parent(j) * [R_j | J_j - J_parent(j)]
//   v = sum_j w_j * (G_j.R * (v_posed - J_j) + G_j.t) + trans
// so the global orientation turns the body about the pelvis J_0(beta) and the translation
// is added last (the SMPL convention).

#include <array>
#include <functional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/base/job.h"
#include "core/body/body_model.h"
#include "core/model/smpl_params.h"

namespace s4d {

// Shape-dependent part, computed once per betas.
struct ShapedBody {
  VertexMatrix vertices;  // v_shaped (rest pose)
  JointMatrix joints;     // J(beta) (rest pose)
};
ShapedBody shapeBody(const BodyModel& model, const std::array<double, 10>& betas);

// Rotation matrix of an axis-angle vector (exact; first order below 1e-12 rad).
Eigen::Matrix3d rodrigues(const Eigen::Vector3d& axisAngle);

// World transforms of the 24 joints for one frame: joint j maps a rest-pose point x of its
// part to rotation[j] * (x - restJoint[j]) + position[j]; position[j] is the world joint
// position (translation included).
struct JointTransforms {
  std::array<Eigen::Matrix3d, 24> rotation;
  std::array<Eigen::Vector3d, 24> position;
  std::array<Eigen::Vector3d, 24> restJoint;
  // As one rigid transform (rest-pose coordinates -> world).
  Eigen::Isometry3d skinningTransform(int joint) const;
};
JointTransforms poseJoints(const BodyModel& model, const JointMatrix& restJoints,
                           const SmplPose& pose, const Eigen::Vector3d& trans);

// The 207 pose-blend features of a pose: (R_j - I) row-major, for j = 1..23.
Eigen::Matrix<double, 207, 1> poseFeatures(const SmplPose& pose);

// One frame: joints (24, world) and, when wanted, vertices (V, world).
struct BodyFrame {
  JointMatrix joints;
  VertexMatrix vertices;
  JointTransforms transforms;
};
BodyFrame evaluateFrame(const BodyModel& model, const ShapedBody& shaped, const SmplPose& pose,
                        const Eigen::Vector3d& trans, bool withVertices = true);

struct LbsOptions {
  bool withVertices = true;  // false: joints only (cheap)
  int threads = 1;           // frames are split over this many std::threads
  int batchFrames = 32;      // frames whose pose blend shapes go through one matrix product
  bool simd = true;          // AVX2/FMA kernel for the pose blend shapes when the CPU has it
};

struct MotionMeshes {
  std::vector<JointMatrix> joints;     // per frame
  std::vector<VertexMatrix> vertices;  // per frame, empty when !withVertices
};
// Evaluates every frame of `motion` (betas from the motion). Checks cancel and reports
// progress per batch. Throws InvalidArgument if poses and trans differ in length.
MotionMeshes evaluateMotion(const BodyModel& model, const SmplMotion& motion,
                            const LbsOptions& options = {}, JobContext* job = nullptr);

// Streams the frames instead of keeping them: `sink(frame, joints, vertices)` is called once
// per frame (from the worker threads when options.threads > 1, frames of one thread in
// order); `vertices` is a per-thread buffer reused for the next frame, empty when
// !withVertices. Avoids holding N meshes (1000 SMPL frames are 165 MB).
using BodyFrameSink =
    std::function<void(std::size_t frame, const JointMatrix& joints, const VertexMatrix& vertices)>;
void forEachBodyFrame(const BodyModel& model, const SmplMotion& motion, const LbsOptions& options,
                      const BodyFrameSink& sink, JobContext* job = nullptr);

// Re-frames (orient, trans) under a rigid world transform T so that the new body equals
// T applied to the old one. `restPelvis` is J_0(beta): the orientation turns about it, so
// trans' = R (J_0 + trans) + t - J_0 (not simply R trans + t).
void reframeRoot(const Eigen::Isometry3d& T, const Eigen::Vector3d& restPelvis,
                 Eigen::Vector3d& orientAxisAngle, Eigen::Vector3d& trans);

}  // namespace s4d
