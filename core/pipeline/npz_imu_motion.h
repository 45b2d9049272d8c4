#pragma once
// The IMU body of a sequence without labels: the mocap npz (mocap_data/*.npz, written by
// Capture > Convert BVH to SMPL or shipped with the capture) at its own rate, sampled on the
// LiDAR frames. Until the sequence is synchronised the mocap clock is taken to start with the
// first LiDAR frame (the default stream clock), so LiDAR frame i shows mocap sample
// round((t_i - t_0) * mocap_framerate). Qt-free.

#include <filesystem>
#include <vector>

#include "core/pipeline/scene_layer_data.h"

namespace s4d::pipeline {

// Throws FormatError naming the npz when it cannot be read.
FrameMotion npzMotionOnLidarFrames(const std::filesystem::path& npz,
                                   const std::vector<double>& lidarTimes, const BodyModel& model);

}  // namespace s4d::pipeline
