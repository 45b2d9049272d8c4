#pragma once
// An IMU mocap suit's view of the performer: joint rotations locally accurate with smooth
// noise; the global heading and translation drift over time; its own clock
// (t_capture = (1 + drift) * t_imu + offset, t_capture = seconds since the LiDAR start).

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "core/model/smpl_params.h"

namespace s4d::synth {

struct ImuModel {
  double rate = 100.0;
  double offset = -1.25;  // capture time at IMU time 0
  double drift = -2e-4;
  double poseNoise = 0.01;
  double headingDriftDegPerMin = 3.0;
  double translationDriftPerSec = 0.01;
};

// Truth at a capture time: SMPL pose (world orientation) and pelvis position in the world.
using TruthFunction = std::function<void(double tCapture, SmplPose& pose, Eigen::Vector3d& pelvis)>;

struct ImuStream {
  std::vector<double> times;            // IMU clock, k / rate
  std::vector<SmplPose> poses;          // world-aligned, drifting
  std::vector<Eigen::Vector3d> pelvis;  // drifting pelvis positions (trans = pelvis - J0)
  std::vector<double> headingDrift;     // radians, the true drift at each sample
  double captureTime(std::size_t k, const ImuModel& m) const {
    return (1 + m.drift) * times[k] + m.offset;
  }
};

// Samples cover capture times [0, seconds] (and the IMU's lead before the LiDAR starts).
ImuStream simulateImu(const ImuModel& model, const TruthFunction& truth, double seconds,
                      std::uint64_t seed);

// Index of the IMU sample nearest to a capture time (as the public tools resample).
std::size_t nearestImuSample(const ImuStream& s, const ImuModel& m, double tCapture);

}  // namespace s4d::synth
