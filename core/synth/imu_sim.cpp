#include "core/synth/imu_sim.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "core/synth/random.h"

namespace s4d::synth {

ImuStream simulateImu(const ImuModel& m, const TruthFunction& truth, double seconds,
                      std::uint64_t seed) {
  ImuStream s;
  Rng rng(seed, kRngImu, 0);
  const double tEnd = (seconds - m.offset) / (1 + m.drift);
  const auto n = static_cast<std::size_t>(std::ceil(std::max(0.0, tEnd) * m.rate)) + 1;
  s.times.reserve(n);
  s.poses.reserve(n);
  s.pelvis.reserve(n);
  std::array<double, 69> noise{};
  const double keep = 0.95, innovation = std::sqrt(1 - keep * keep);  // AR(1): smooth jitter
  Eigen::Vector3d walk = Eigen::Vector3d::Zero();
  double headingWalk = 0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  const double dt = 1.0 / m.rate;
  for (std::size_t k = 0; k < n; ++k) {
    const double tImu = k * dt;
    const double tCap = std::clamp((1 + m.drift) * tImu + m.offset, 0.0, seconds);
    SmplPose pose;
    Eigen::Vector3d pelvis;
    truth(tCap, pose, pelvis);
    if (k == 0) origin = pelvis;
    for (int j = 0; j < 69; ++j) {
      noise[j] = keep * noise[j] + innovation * rng.normal(m.poseNoise);
      pose[3 + j] += noise[j];
    }
    headingWalk += rng.normal(0.002 * std::sqrt(dt));
    const double heading = m.headingDriftDegPerMin / 60.0 * M_PI / 180.0 * tImu + headingWalk;
    walk.x() += rng.normal(m.translationDriftPerSec * std::sqrt(dt));
    walk.y() += rng.normal(m.translationDriftPerSec * std::sqrt(dt));
    walk.z() += rng.normal(0.2 * m.translationDriftPerSec * std::sqrt(dt));
    const Eigen::Matrix3d Rd =
        Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d aa(pose[0], pose[1], pose[2]);
    const double angle = aa.norm();
    const Eigen::Matrix3d R0 = angle > 1e-12
                                   ? Eigen::AngleAxisd(angle, aa / angle).toRotationMatrix()
                                   : Eigen::Matrix3d::Identity();
    const Eigen::AngleAxisd drifted(Rd * R0);
    const Eigen::Vector3d daa = drifted.axis() * drifted.angle();
    for (int c = 0; c < 3; ++c) pose[c] = daa[c];
    s.times.push_back(tImu);
    s.poses.push_back(pose);
    s.pelvis.push_back(Rd * (pelvis - origin) + origin + walk);
    s.headingDrift.push_back(heading);
  }
  return s;
}

std::size_t nearestImuSample(const ImuStream& s, const ImuModel& m, double tCapture) {
  const double tImu = (tCapture - m.offset) / (1 + m.drift);
  const double k = std::round(tImu * m.rate);
  return static_cast<std::size_t>(std::clamp(k, 0.0, static_cast<double>(s.times.size() - 1)));
}

}  // namespace s4d::synth
