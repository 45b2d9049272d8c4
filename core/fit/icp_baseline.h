#pragma once
// The baseline the joint fit is compared with, as the public SLOPER4D tools do it: per
// frame, rigid ICP (rotation + translation) of the IMU mesh's visible-surface samples onto
// the frame's human points; frames with too few points keep the IMU root.

#include "core/base/job.h"
#include "core/fit/fit_input.h"
#include "core/fit/fit_options.h"
#include "core/fit/segment_fitter.h"

namespace s4d::fit {

struct IcpOptions {
  int iterations = 30;
  double convergence = 1e-5;  // metres: stop when the update moves the body less
};

// Frames [first, last]; uses options.sampleResolution, minHumanPoints, maxCorrespondence.
// The result's loss terms stay zero; frameDataRms is the final RMS point-to-point distance.
FitResult icpBaseline(const FitInput& input, int first, int last, const FitOptions& options,
                      JobContext& job, const IcpOptions& icp = {});

}  // namespace s4d::fit
