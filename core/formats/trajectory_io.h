#pragma once
// Readers and writers of pose trajectories in text form:
//   SLOPER4D lidar_trajectory.txt   frame_id x y z qx qy qz qw timestamp  (scalar-last)
//   TUM                              timestamp tx ty tz qx qy qz qw        ('#' comments)
//   KITTI odometry poses             r11 r12 r13 tx r21 r22 r23 ty r31 r32 r33 tz
//   capture-time pose text           <YYYY-MM-DD-hh-mm-ss-mmm> + the 12 KITTI values
//                                    (PJLab SensorsCalibration "<sensor>-pose.txt")
// Readers throw FormatError("<file>: line N: <problem>") on wrong column counts, text that is
// not a number, NaN/Inf and degenerate rotations. Quaternions are normalized (one warning
// per file when some were far from unit length); rotation matrices are projected onto the
// nearest rotation. Writers replace the file atomically.

#include <filesystem>
#include <string_view>

#include "core/model/pose.h"

namespace s4d {

enum class TrajectoryFormat { Sloper4d, Tum, Kitti, CaptureTimePose };

struct TrajectoryReadOptions {
  // A quaternion whose norm differs from 1 by more than this is still normalized, but the
  // file gets a warning (TUM ground truth printed with 4 decimals is ~1e-4 off).
  double unitNormTolerance = 1e-3;
  // A rotation matrix whose R^T R differs from identity by more than this (max abs entry)
  // is refused: it is not a rotation. Smaller errors are projected away silently.
  double rotationTolerance = 1e-2;
  // KITTI has no time column: time = startTime + index / rateHz, or the index when
  // rateHz <= 0.
  double kittiRateHz = 0.0;
  double kittiStartTime = 0.0;
};

struct TrajectoryWriteOptions {
  // Digits after the point for TUM and KITTI (SLOPER4D is fixed by its format: %.6f and %.3f).
  int timeDecimals = 6;
  int valueDecimals = 9;
};

// SLOPER4D: frameId from column 1, time from column 9.
Trajectory readSloperTrajectory(const std::filesystem::path& path,
                                const TrajectoryReadOptions& options = {});
// Lines "%d %.6f x7 %.3f"; a pose with frameId < 0 is written with its index.
void writeSloperTrajectory(const std::filesystem::path& path, const Trajectory& trajectory);

// TUM: frameId = -1.
Trajectory readTumTrajectory(const std::filesystem::path& path,
                             const TrajectoryReadOptions& options = {});
void writeTumTrajectory(const std::filesystem::path& path, const Trajectory& trajectory,
                        const TrajectoryWriteOptions& options = {});

// KITTI: frameId = line index among poses (0-based), time from the options.
Trajectory readKittiTrajectory(const std::filesystem::path& path,
                               const TrajectoryReadOptions& options = {});
void writeKittiTrajectory(const std::filesystem::path& path, const Trajectory& trajectory,
                          const TrajectoryWriteOptions& options = {});

// Capture-time pose text: time = the capture time as seconds since the Unix epoch, read as
// UTC (the file states no zone); frameId = line index among poses.
Trajectory readCaptureTimePoses(const std::filesystem::path& path,
                                const TrajectoryReadOptions& options = {});

// Parses "2021-10-26-16-21-29-468" (also with '_' or ':' or '.' or ' ' separators) into UTC
// Unix seconds. False when the text is not such a time.
bool parseCaptureTime(std::string_view text, double& unixSeconds);

// Looks at the first data line: 9 columns with an integer first -> Sloper4d, 8 -> Tum,
// 12 -> Kitti, 13 with a date first -> CaptureTimePose. Throws FormatError otherwise.
TrajectoryFormat detectTrajectoryFormat(const std::filesystem::path& path);
Trajectory readTrajectory(const std::filesystem::path& path, TrajectoryFormat format,
                          const TrajectoryReadOptions& options = {});

}  // namespace s4d
