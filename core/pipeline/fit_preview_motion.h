#pragma once
// What the 3D view's fitted body shows while fits are reviewed: the accepted fits
// (acceptedFitMotion) with one more fit, usually a pending one, laid over its frames, so the
// IMU body (before) and the fitted body (after) can be compared. Qt-free.

#include <vector>

#include "core/pipeline/fit_records.h"
#include "core/pipeline/scene_layer_data.h"

namespace s4d {
class ProjectStore;
}

namespace s4d::pipeline {

// `extra` may be null (accepted fits only). Frames outside every shown fit have no body.
FrameMotion fitPreviewMotion(const SceneLayerData& data, ProjectStore& store,
                             const pipeline::FitRecord* extra);

// LiDAR frame of each label row of the IMU motion (-1 where none shows it).
std::vector<int> lidarFrameOfRow(const FrameMotion& imu);

}  // namespace s4d::pipeline
