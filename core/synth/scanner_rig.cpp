#include "core/synth/scanner_rig.h"

#include <algorithm>
#include <cmath>

#include "core/synth/random.h"

namespace s4d::synth {
namespace {
Eigen::Matrix3d rot(double a, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(a, axis).toRotationMatrix();
}
constexpr double kHeadHeight = 1.68;  // helmet LiDAR above the ground under the follower
}  // namespace

RigCalibration makeRig(int width, int height, double fps, double tiltDeg) {
  RigCalibration rig;
  rig.tiltDeg = tiltDeg;
  rig.headToSensor.linear() = rot(rig.mountYawDeg * M_PI / 180, Eigen::Vector3d::UnitZ()) *
                              rot(tiltDeg * M_PI / 180, Eigen::Vector3d::UnitY());
  rig.headToSensor.translation() = Eigen::Vector3d(0, 0, 0);
  // Camera in the head frame: OpenCV axes, pitched 10 degrees down, below and ahead.
  Eigen::Matrix3d camAxes;  // columns: camera x, y, z in head coordinates
  camAxes.col(0) = -Eigen::Vector3d::UnitY();
  camAxes.col(1) = -Eigen::Vector3d::UnitZ();
  camAxes.col(2) = Eigen::Vector3d::UnitX();
  Eigen::Isometry3d headToCam = Eigen::Isometry3d::Identity();  // camera pose in head
  headToCam.linear() = rot(-10 * M_PI / 180, Eigen::Vector3d::UnitY()) * camAxes;
  headToCam.translation() = Eigen::Vector3d(0.08, 0.0, -0.10);
  // lidar2cam maps sensor coordinates to camera coordinates.
  rig.lidarToCamera = headToCam.inverse() * rig.headToSensor;

  CameraIntrinsics& k = rig.intrinsics;
  k.width = width;
  k.height = height;
  k.fps = fps;
  k.fx = 0.3125 * width;
  k.fy = k.fx * 0.9996;
  k.cx = 0.5 * width + 0.006 * width;
  k.cy = 0.5 * height - 0.004 * height;
  k.dist = {-0.06, 0.008, 0.0004, -0.0003, 0.0};
  return rig;
}

ScannerPath ScannerPath::build(const PerformerScript& performer, const Scene& scene, double seconds,
                               std::uint64_t seed) {
  ScannerPath path;
  Rng rng(seed, kRngScanner, 0);
  // Random phases of the head motion so seeds differ.
  double ph[6];
  for (double& p : ph) p = rng.uniform(0, 2 * M_PI);
  const int n = static_cast<int>(std::ceil((seconds + 1.0) * path.rate_)) + 1;
  const double dt = 1.0 / path.rate_;
  const auto p0 = performer.at(0);
  const Eigen::Vector2d back(-std::cos(p0.heading), -std::sin(p0.heading));
  Eigen::Vector2d pos = p0.pelvisXY + 3.0 * back + 0.8 * Eigen::Vector2d(-back.y(), back.x());
  double yaw = p0.heading;
  path.samples_.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double t = i * dt;
    const auto p = performer.at(std::min(t, seconds));
    const Eigen::Vector2d fwd(std::cos(p.heading), std::sin(p.heading));
    const Eigen::Vector2d left(-fwd.y(), fwd.x());
    const double follow = 3.2 + 0.9 * std::sin(0.21 * t + ph[0]);
    const Eigen::Vector2d target = p.pelvisXY - follow * fwd + 0.9 * left;
    pos += (target - pos) * std::min(1.0, dt / 0.9);  // lag like a person catching up
    Eigen::Vector2d toPerf = p.pelvisXY - pos;
    const double dist = toPerf.norm();
    if (dist < 2.0 || dist > 5.0) {
      const double keep = std::clamp(dist, 2.0, 5.0);
      pos = p.pelvisXY - toPerf.normalized() * keep;
      toPerf = p.pelvisXY - pos;
    }
    const double look = std::atan2(toPerf.y(), toPerf.x());
    yaw += std::remainder(look - yaw, 2 * M_PI) * std::min(1.0, dt / 0.35);
    Sample s;
    const double bob = 0.015 * std::sin(2 * M_PI * 1.8 * t + ph[1]);
    s.head =
        Eigen::Vector3d(pos.x(), pos.y(), scene.heightAt(pos.x(), pos.y()) + kHeadHeight + bob);
    s.yaw = yaw + 0.06 * std::sin(0.7 * t + ph[2]) + 0.03 * std::sin(1.9 * t + ph[3]);
    s.pitch = 0.08 + 0.04 * std::sin(1.1 * t + ph[4]);  // positive: looking down a little
    s.roll = 0.025 * std::sin(0.9 * t + ph[5]);
    path.samples_.push_back(s);
  }
  return path;
}

ScannerPath::Sample ScannerPath::sampleAt(double t) const {
  const double x = std::clamp(t * rate_, 0.0, static_cast<double>(samples_.size() - 1));
  const auto i = std::min(static_cast<std::size_t>(x), samples_.size() - 2);
  const double w = x - i;
  const Sample &a = samples_[i], &b = samples_[i + 1];
  Sample s;
  s.head = a.head + (b.head - a.head) * w;
  s.yaw = a.yaw + std::remainder(b.yaw - a.yaw, 2 * M_PI) * w;
  s.pitch = a.pitch + (b.pitch - a.pitch) * w;
  s.roll = a.roll + (b.roll - a.roll) * w;
  return s;
}

Eigen::Isometry3d ScannerPath::headPose(double t) const {
  const Sample s = sampleAt(t);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rot(s.yaw, Eigen::Vector3d::UnitZ()) * rot(s.pitch, Eigen::Vector3d::UnitY()) *
                  rot(s.roll, Eigen::Vector3d::UnitX());
  pose.translation() = s.head;
  return pose;
}

Eigen::Vector2d ScannerPath::groundXY(double t) const {
  return sampleAt(t).head.head<2>();
}

double ScannerPath::walkingSpeed(double t) const {
  const double dt = 1.0 / rate_;
  return (groundXY(t + dt) - groundXY(t)).norm() / dt;
}

}  // namespace s4d::synth
