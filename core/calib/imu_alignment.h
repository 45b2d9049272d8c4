#pragma once
// IMU to world: the IMU suit's root trajectory lives in its own horizontal frame (its
// heading is arbitrary); aligning it to the performer's LiDAR-derived trajectory in the XY
// plane gives R_WI (a rotation about world Z) and a translation. Least squares in 2D
// (Umeyama without scale: SVD of the cross-covariance); Z is left to the ground plane.

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace s4d::calib {

struct ImuAlignmentOptions {
  int minSamples = 3;
  // The samples must spread at least this far (metres, RMS about their mean) in XY, or the
  // heading is not observable.
  double minSpread = 0.2;
  void check() const;  // throws InvalidArgument
};

struct ImuAlignment {
  double yawRad = 0;                                       // rotation about Z
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // R_WI (about Z only)
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // XY offset; z = mean difference
  double rmsErrorXY = 0;                                   // metres, after alignment
  // p_world = rotation * p_imu + translation
  Eigen::Vector3d apply(const Eigen::Vector3d& imu) const { return rotation * imu + translation; }
};

// imu[i] and lidar[i] are the same instant (resample beforehand). Throws InvalidArgument
// when the lengths differ, a sample is
// NaN, there are too few samples, or they do not spread (standing still).
ImuAlignment alignImuToWorld(const std::vector<Eigen::Vector3d>& imu,
                             const std::vector<Eigen::Vector3d>& lidar,
                             const ImuAlignmentOptions& options = {});

}  // namespace s4d::calib
