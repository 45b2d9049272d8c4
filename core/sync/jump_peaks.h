#pragma once
// Jumps in the IMU motion (FORMATS.md, the public tools' rule): both feet peak within 5
// frames, the two peak heights differ by less than 0.05 m, each peak's prominence exceeds
// 0.2 m. Foot heights come from SMPL forward kinematics of the motion (world Z up).

#include <vector>

#include "core/body/body_model.h"
#include "core/model/smpl_params.h"

namespace s4d::sync {

// Per frame heights (world z, metres) of the two ankle joints and the frame times.
struct FootHeights {
  std::vector<double> times;  // seconds on the motion's own clock
  std::vector<double> left, right;
};

// Forward kinematics of every frame (joints only). Times are motion.times when present,
// else k / motion.framerate. Throws InvalidArgument when neither gives times or when poses
// and trans differ in length.
FootHeights computeFootHeights(const BodyModel& model, const SmplMotion& motion);

struct JumpPeak {
  double time = 0;  // sub-frame apex time (ballistic fit of the mean foot height)
  double leftTime = 0, rightTime = 0;  // sample times of each foot's peak
  double height = 0;                   // mean of the two feet's peak heights
  double prominence = 0;               // the smaller of the two feet's prominences
};

struct JumpPeakOptions {
  int maxFootLagFrames = 5;           // both feet peak within this many frames
  double maxHeightDifference = 0.05;  // metres between the two feet's peaks
  double minProminence = 0.2;         // metres, for each foot
  double refineHalfWindow = 0.12;     // seconds of samples in the first apex parabola
  // Then the apex of the mean foot height as a ballistic flight (known curvature `gravity`)
  // from the samples within this many seconds of it (refineFlightApex). 0 = off.
  double flightHalfWindow = 0.22;
  double gravity = 9.81;
};

// Jumps in time order. Throws InvalidArgument when the arrays differ in length.
std::vector<JumpPeak> detectJumpPeaks(const FootHeights& feet, const JumpPeakOptions& options = {});

}  // namespace s4d::sync
