#pragma once
// The joint fit of one segment of LiDAR frames (the SLOPER4D optimization), with Ceres:
//   L = L_smt + w_contact L_sc + w_prior L_pri + w_m2p L_m2p
//   L_smt = w_trans L_trans + w_orient L_orit + w_joints L_jts
// over each frame's global translation and orientation and, with options.poseMode, the body
// pose of the legs and spine (or all 23 joints) as corrections of the IMU pose, kept near it
// by L_pri (frame_geometry.h, pose_chain.h keep every residual cheap). L_m2p is a Chamfer term
// between the frame's human points and samples of the IMU mesh visible from the sensor
// (point-to-plane from points to samples, point-to-point back, Cauchy loss), re-associated
// over a few outer rounds; L_sc pulls stable feet onto the local scene plane and keeps them
// from sliding, and pushes any sunk foot vertex up to the plane (w_penetration); L_pri keeps the
// orientation and the frame-to-frame translation near the IMU's.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/base/job.h"
#include "core/fit/fit_input.h"
#include "core/fit/fit_options.h"
#include "core/model/smpl_params.h"

namespace s4d::fit {

// Final cost of each term (Ceres cost = half the weighted sum of squares).
struct LossTerms {
  double meshToPoints = 0, contact = 0, footSlide = 0, prior = 0, priorVelocity = 0;
  double smoothTrans = 0, smoothOrient = 0, smoothJoints = 0, boundary = 0, posePrior = 0;
  double total() const {
    return meshToPoints + contact + footSlide + prior + priorVelocity + smoothTrans + smoothOrient +
           smoothJoints + boundary + posePrior;
  }
};

struct FitResult {
  int first = 0, last = -1;             // input frame indices (inclusive)
  std::vector<SmplPose> poses;          // (n, 72)
  std::vector<Eigen::Vector3d> trans;   // (n, 3)
  std::vector<double> frameDataRms;     // per frame: RMS point-to-plane distance (m), NaN = no data
  std::vector<double> frameDataRmsImu;  // the same for the IMU motion (before the fit)
  LossTerms initial, final;
  int iterations = 0;
  double seconds = 0;
  // Why the solve failed (a non-finite residual, Ceres' own failure, a non-finite or worse
  // result), empty when it succeeded. A failed segment's poses are the IMU's.
  std::string failure;
  std::string termination;  // Ceres' termination of the last round ("CONVERGENCE", ...)
  bool failed() const { return !failure.empty(); }
  std::size_t size() const { return poses.size(); }
};

// The previous segment's result on frames this segment overlaps: they are pulled toward it.
struct BoundaryAnchor {
  int first = 0;  // input frame index of anchor[0]
  std::vector<SmplPose> poses;
  std::vector<Eigen::Vector3d> trans;
};

// Fits frames [first, last] of `input`. Throws InvalidArgument for a bad range or options,
// Cancelled when `job` is cancelled (checked between Ceres iterations).
FitResult fitSegment(const FitInput& input, int first, int last, const FitOptions& options,
                     JobContext& job, const BoundaryAnchor* anchor = nullptr);

}  // namespace s4d::fit
