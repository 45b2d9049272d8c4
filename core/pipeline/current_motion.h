#pragma once
// The sequence's current motion of the performer: the IMU motion of the label file
// (second_person pose / mocap_trans on the LiDAR frames of frame_num), with every fit
// segment whose fit.result is "accepted" replaced by its fit.motion (annotation_kinds.h).
// The fitter's GUI, eval and export all read the motion through this one function.

#include <cstdint>
#include <string>
#include <vector>

#include "core/labels/labels.h"
#include "core/model/smpl_params.h"

namespace s4d {
class ProjectStore;
}

namespace s4d::pipeline {

struct CurrentMotion {
  SmplMotion motion;  // one entry per label frame (frame_num order), betas of the labels
  // Per frame: the id of the accepted segment it comes from, or empty for the IMU motion.
  std::vector<std::string> segmentOfFrame;
  int acceptedSegments = 0;
  std::size_t fittedFrames() const;
};

// `store` may be null (no project: the IMU motion alone). Accepted segments are applied in
// key order, so a later segment wins where two overlap. Throws FormatError naming the
// project file and the segment when an accepted fit.motion is malformed (missing arrays,
// wrong lengths, a range outside the label frames, NaN); InvalidArgument when the labels'
// pose and mocap_trans differ in length.
CurrentMotion currentMotion(const labels::Labels& labels, ProjectStore* store);

}  // namespace s4d::pipeline
