#pragma once
// The fitted body the 3D view shows as "fitted (accepted)": the project's fit.motion of every
// segment whose fit.result is accepted (core/export currentMotion), indexed by LiDAR frame
// like the IMU motion; frames outside accepted segments have no body. Qt-free.

#include <string>

#include "core/pipeline/scene_layer_data.h"

namespace s4d {
class ProjectStore;
}

namespace s4d::pipeline {

// Empty when no segment is accepted. Throws FormatError naming the project file for a
// malformed accepted fit.motion.
FrameMotion acceptedFitMotion(const SceneLayerData& data, ProjectStore& store);

// Changes whenever the accepted set may have changed (fit.result entries, fit.motion count):
// a cheap check before re-reading the motions after a project edit.
std::string acceptedFitSignature(ProjectStore& store);

}  // namespace s4d::pipeline
