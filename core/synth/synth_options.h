#pragma once
// Options of the synthetic capture generator. Defaults match the real SLOPER4D sensors
// (Ouster-like 128 x 1024 LiDAR at 20 Hz, 1920 x 1080 camera at 30 fps, IMU suit at 100 Hz).

#include <cstdint>
#include <filesystem>
#include <string>

namespace s4d::synth {

struct SynthOptions {
  double seconds = 20.0;   // length of the capture; at least kMinSeconds
  std::uint64_t seed = 1;  // same seed and options -> byte-identical files
  std::string sequenceName = "seq001_synth";
  std::filesystem::path modelNpz;  // SMPL-layout .npz; empty = the procedural body model

  // LiDAR (spinning, tilted down on the scanning person's helmet).
  int lidarBeams = 128;
  int lidarColumns = 1024;
  double lidarRate = 20.0;            // Hz
  double lidarVerticalFovDeg = 45.0;  // symmetric about the spin plane
  double lidarTiltDeg = 45.0;         // spin plane pitched down this much
  double lidarMaxRange = 100.0;       // metres; no return beyond
  double rangeNoise = 0.01;           // metres, standard deviation
  double dropoutRate = 0.02;          // fraction of returns lost
  double strayRate = 0.0005;          // fraction of rays giving a spurious point

  // Camera.
  int videoWidth = 1920;
  int videoHeight = 1080;
  double fps = 30.0;
  double videoOffset = 0.35;   // seconds: t_lidar = (1 + drift) * t_video + lidarStart + this
  double videoDrift = 1.0e-4;  // relative clock rate error

  // IMU suit.
  double imuRate = 100.0;
  double imuOffset = -1.25;  // seconds, same convention, relative to the LiDAR start
  double imuDrift = -2.0e-4;
  double imuPoseNoise = 0.01;  // radians per joint angle, standard deviation
  double imuHeadingDriftDegPerMin = 3.0;
  double imuTranslationDriftPerSec = 0.01;  // metres of random walk per sqrt(second)

  // 2D detections.
  double boxNoise = 0.02;           // fraction of the box size, standard deviation
  double keypointNoise = 3.0;       // pixels at 1080 rows, scaled with the height
  double missRate = 0.05;           // fraction of frames where the performer is missed
  double falsePositiveRate = 0.05;  // expected false positives per frame
  int passersBy = 2;

  int threads = 2;  // worker threads for LiDAR and video frames (0 = hardware concurrency)

  static constexpr double kMinSeconds = 5.0;
  // Throws InvalidArgument naming the first bad field.
  void check() const;
};

// Light settings for tests: 32 x 256 LiDAR, 320 x 180 video, short.
SynthOptions lightSynthOptions(double seconds = 6.0);

}  // namespace s4d::synth
