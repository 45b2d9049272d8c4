#pragma once
// Per-frame refinement of the camera extrinsic (SLOPER4D's L_cam): starting from the
// calibrated world -> camera pose of a video frame (lidar2cam * world2lidar), a small
// correction is found that minimises
//   L_cam = l_kpt MSE(2D keypoints, projected SMPL joints) + l_box (1 - IoU(2D box, box of
//   the projected body))
// plus a prior that keeps the correction small (a frame with few detections stays near the
// calibration). Frames without keypoints or box keep the calibrated pose.

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/base/job.h"
#include "core/model/camera.h"
#include "core/model/detection.h"

namespace s4d::fit {

// The SMPL joint a COCO-17 keypoint stands for (shoulders, elbows, wrists, hips, knees,
// ankles); -1 for the face points (nose, eyes, ears), which SMPL has no joint for.
int smplJointOfCoco(int cocoIndex);

struct CameraRefinementOptions {
  double wKeypoints = 1.0;         // l_kpt (on keypoint errors in units of pixelScale)
  double wBox = 100.0;             // l_box (on 1 - IoU)
  double pixelScale = 10.0;        // pixels: a keypoint error of this size costs 1 * l_kpt
  double keypointRobust = 3.0;     // Cauchy scale in pixelScale units (detector outliers)
  double minConfidence = 0.3;      // keypoints below this confidence are ignored
  int minKeypoints = 4;            // fewer (and no box): the frame is not refined
  double rotationSigma = 0.035;    // radians: prior on the correction (about 2 degrees)
  double translationSigma = 0.05;  // metres
  int iterations = 30;             // Ceres iterations per frame
  // The gate: a frame keeps its calibrated pose unless the correction is both plausible and
  // significant, so refining a right calibration against noisy detections changes nothing.
  // With keypoints: the robust keypoint cost must drop, per parameter (6), by more than
  // `significance` times the cost left per remaining degree of freedom (an F-test: pure
  // noise fitting drops it by about 1). Box only: 1 - IoU must drop by at least minBoxGain.
  bool gate = true;
  double significance = 4.0;
  double minBoxGain = 0.05;
  double maxRotation = 0.1;      // radians: larger corrections are implausible (about 6 deg)
  double maxTranslation = 0.15;  // metres

  // Throws InvalidArgument naming the first bad field.
  void check() const;
};

// What one video frame offers: the 2D detections and the body there (world coordinates).
struct CameraFrameObservation {
  Eigen::Isometry3d worldToCamera = Eigen::Isometry3d::Identity();  // the calibrated start
  std::optional<CocoSkeleton> keypoints;     // detector or annotator keypoints
  std::optional<Box2d> box;                  // the performer's 2D box
  std::array<Eigen::Vector3d, 24> joints{};  // SMPL joints
  std::vector<Eigen::Vector3d> boxVertices;  // body vertices whose projection bounds the box
};

struct CameraFrameRefinement {
  Eigen::Isometry3d worldToCamera = Eigen::Isometry3d::Identity();  // refined (or the start)
  bool refined = false;
  bool gated = false;  // a correction was found but refused by the gate (pose kept)
  int keypointsUsed = 0;
  bool boxUsed = false;
  // Against this frame's own detections: RMS keypoint error (px) and 1 - IoU.
  double keypointRmsBefore = 0, keypointRmsAfter = 0;
  double boxLossBefore = 0, boxLossAfter = 0;
};

// One result per observation, in order. Checks cancel between frames.
std::vector<CameraFrameRefinement> refineCameraPerFrame(
    const CameraIntrinsics& camera, const std::vector<CameraFrameObservation>& frames,
    const CameraRefinementOptions& options, JobContext& job);

// Bounds of the projected points (nullopt when any is behind the camera).
std::optional<Box2d> projectedBounds(const CameraIntrinsics& camera,
                                     const Eigen::Isometry3d& worldToCamera,
                                     const std::vector<Eigen::Vector3d>& points);

}  // namespace s4d::fit
