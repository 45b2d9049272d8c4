#pragma once
// The scanning person: a helmet carrying the LiDAR and the camera, following the performer
// at 2-5 m with natural head motion. Frames:
//   head   x forward, y left, z up (level when the head is level), at SMPL joint 15;
//   sensor the LiDAR: head * Rz(mountYaw) * Ry(tilt) (spin axis pitched down by `tilt`
//          toward a direction `mountYaw` left of the facing, so the performer ahead falls
//          where the tilted scan pattern covers both the feet and the head);
//   camera OpenCV axes (x right, y down, z forward), looking along the head's x.

#include <vector>

#include <Eigen/Geometry>

#include "core/model/camera.h"
#include "core/synth/performer_script.h"
#include "core/synth/scene.h"

namespace s4d::synth {

struct RigCalibration {
  double tiltDeg = 45.0;
  double mountYawDeg = 55.0;
  Eigen::Isometry3d headToSensor = Eigen::Isometry3d::Identity();   // sensor pose in head
  Eigen::Isometry3d lidarToCamera = Eigen::Isometry3d::Identity();  // SLOPER4D lidar2cam
  CameraIntrinsics intrinsics;
};

// The rig for a video size: a wide-angle lens (like the helmet camera of SLOPER4D) with
// mild barrel distortion, the camera 10 cm below and 8 cm in front of the LiDAR.
RigCalibration makeRig(int width, int height, double fps, double tiltDeg);

class ScannerPath {
 public:
  // Samples the follower's path at 100 Hz over [0, seconds] (plus a margin).
  static ScannerPath build(const PerformerScript& performer, const Scene& scene, double seconds,
                           std::uint64_t seed);
  // Head frame -> world at time t (capture clock, seconds since start); interpolated.
  Eigen::Isometry3d headPose(double t) const;
  Eigen::Isometry3d sensorPose(double t, const RigCalibration& rig) const {
    return headPose(t) * rig.headToSensor;
  }
  // World -> camera (SLOPER4D cam_pose = lidar2cam * world2lidar).
  Eigen::Isometry3d worldToCamera(double t, const RigCalibration& rig) const {
    return rig.lidarToCamera * sensorPose(t, rig).inverse();
  }
  // Ground position and heading of the follower (to pose the first person's body).
  Eigen::Vector2d groundXY(double t) const;
  double walkingSpeed(double t) const;

 private:
  struct Sample {
    Eigen::Vector3d head;
    double yaw, pitch, roll;
  };
  Sample sampleAt(double t) const;
  std::vector<Sample> samples_;
  double rate_ = 100.0;
};

}  // namespace s4d::synth
