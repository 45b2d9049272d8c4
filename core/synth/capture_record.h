#pragma once
// Everything the generator produced that the label, parameter and ground-truth writers need.
// Internal to core/synth.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/model/pose.h"
#include "core/synth/detection_sim.h"
#include "core/synth/imu_sim.h"
#include "core/synth/performer_body.h"
#include "core/synth/scanner_rig.h"
#include "core/synth/synth_options.h"

namespace s4d::synth {

struct CaptureRecord {
  SynthOptions options;
  double lidarStart = 0;
  RigCalibration rig;
  Eigen::Vector3d restPelvis = Eigen::Vector3d::Zero();
  std::array<double, 10> betas{}, scannerBetas{};

  // Per LiDAR frame.
  std::vector<double> lidarCaptureTimes;  // seconds since the start
  Trajectory lidarTrajectory;             // sensor -> world, absolute LiDAR clock
  std::vector<std::string> pcdStems;
  std::vector<TrueBodyFrame> truth;    // the performer's true SMPL parameters
  std::vector<TrueBodyFrame> scanner;  // the scanning person (standing posture)
  std::vector<std::vector<std::uint32_t>> humanIndices;
  std::vector<std::vector<Eigen::Vector3f>> humanPoints;
  std::vector<std::array<Eigen::Vector3d, 24>> truthJoints;

  // Video.
  int videoFrames = 0;
  std::vector<Eigen::Matrix4d> videoCamPose;                 // world -> camera per video frame
  std::vector<std::array<Eigen::Vector3d, 24>> videoJoints;  // true joints per video frame
  std::vector<PersonView> videoPerformer;                    // true box / keypoints per frame
  std::vector<SimulatedDetection> detections;

  // IMU.
  ImuModel imuModel;
  ImuStream imu;

  std::vector<double> jumpApex;         // capture clock
  std::vector<std::string> segmentLog;  // "t0 t1 activity" lines

  double videoTime(int j) const { return j / options.fps; }
  double videoCaptureTime(int j) const {
    return (1 + options.videoDrift) * videoTime(j) + options.videoOffset;
  }
  double lidarTime(double tCapture) const { return lidarStart + tCapture; }
};

// Writers (capture_writers.cpp).
void writeLabelsPickle(const std::filesystem::path& path, const CaptureRecord& r);
void writeDatasetParams(const std::filesystem::path& path, const CaptureRecord& r);
void writeGroundTruth(const std::filesystem::path& dir, const CaptureRecord& r);
void writeImuFiles(const std::filesystem::path& sequenceDir, const CaptureRecord& r,
                   const BodyModel& model);

}  // namespace s4d::synth
