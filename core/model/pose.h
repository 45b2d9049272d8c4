#pragma once
// A timestamped rigid pose and trajectories of them.

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace s4d {

// Pose of a body in the world: p_world = rotation * p_body + translation.
struct TimedPose {
  double time = 0.0;  // seconds, on the stream's own clock
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  int frameId = -1;  // SLOPER4D frame_id when the source has one

  Eigen::Isometry3d isometry() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = rotation.toRotationMatrix();
    t.translation() = translation;
    return t;
  }
};

using Trajectory = std::vector<TimedPose>;

}  // namespace s4d
