#pragma once
// Per-frame geometry of the IMU body, precomputed once so the optimizer never skins a mesh:
// a rigid change of the root (orientation R about the pelvis, translation t) moves every
// point as x = R a + J0 + t, where a is the point's offset from the pelvis in the IMU pose.
// Body-pose corrections turn each point rigidly with the joint that skins it most
// (pose_chain.h), so the joints' IMU rotations and each point's joint are kept too.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "core/base/job.h"
#include "core/fit/fit_input.h"
#include "core/fit/fit_options.h"

namespace s4d::fit {

struct FrameGeometry {
  Eigen::Matrix3d imuRotation = Eigen::Matrix3d::Identity();  // global orientation
  std::array<Eigen::Vector3d, 24> jointOffsets;               // a of the joints (a[0] = 0)
  std::array<Eigen::Matrix3d, 24> jointRotations;             // global joint rotations (IMU)
  std::vector<Eigen::Vector3d> sampleOffsets;  // visible-surface samples from the sensor
  std::vector<Eigen::Vector3d> sampleNormals;  // their face normals (IMU pose, world axes)
  std::vector<int> sampleJoints;               // the joint skinning each sample most
  // Foot sole sets: 0 left heel, 1 left toe, 2 right heel, 3 right toe.
  std::array<std::vector<Eigen::Vector3d>, 4> footOffsets;
  std::array<std::vector<int>, 4> footJoints;  // the joint skinning each foot vertex most
  std::array<bool, 4> footStable{};            // moves slower than options.stableFootSpeed (IMU)
};

struct BodyGeometry {
  Eigen::Vector3d restPelvis = Eigen::Vector3d::Zero();  // J0(betas)
  std::array<int, 24> parents{};                         // the model's kinematic tree
  std::vector<FrameGeometry> frames;                     // one per input frame in range
};

// Geometry of frames [first, last] (inclusive). Foot stability uses the neighbouring IMU
// frames (also outside the range). Reports progress, checks cancel.
BodyGeometry computeBodyGeometry(const FitInput& input, int first, int last,
                                 const FitOptions& options, JobContext& job);

// World position of an offset under a root correction.
inline Eigen::Vector3d placeOffset(const Eigen::Matrix3d& correction, const Eigen::Vector3d& a,
                                   const Eigen::Vector3d& restPelvis, const Eigen::Vector3d& t) {
  return correction * a + restPelvis + t;
}

}  // namespace s4d::fit
