#pragma once
// Fills the frames between detector keyframes: boxes of the same person on two consecutive
// keyframes (matched by IoU) are interpolated linearly in between, so a detector run every
// `stride` frames still gives the tracker a box on every frame.

#include <vector>

#include "core/model/detection.h"

namespace s4d::detect {

struct BoxInterpolationOptions {
  // Two boxes on consecutive keyframes are the same person when their IoU is at least this
  // (one-to-one, best total overlap). People moving fast at a long stride overlap less.
  double minIou = 0.3;
};

// `detections` holds the detections of the keyframes (Detection::frame set); `keyframes` the
// frames the detector ran on, ascending (a keyframe without people is still a keyframe: it
// stops interpolation across it). Returns the keyframe detections plus, for each matched
// pair on keyframes k0 < k1, one box per frame strictly between them with corners and score
// linear in the frame. Sorted by frame, then by the order of k0's detections. Throws
// InvalidArgument for unsorted keyframes or a detection on a frame that is not a keyframe.
std::vector<Detection> interpolateBetweenKeyframes(const std::vector<Detection>& detections,
                                                   const std::vector<int>& keyframes,
                                                   const BoxInterpolationOptions& options = {});

}  // namespace s4d::detect
