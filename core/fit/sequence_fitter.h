#pragma once
// A whole range of frames fitted segment by segment: segments of options.segmentFrames
// frames share options.overlapFrames frames with their predecessor; the shared frames are
// pulled toward the previous result (boundary term) and cross-faded linearly, so the joined
// motion has no step at the seams.

#include <vector>

#include "core/base/job.h"
#include "core/fit/fit_input.h"
#include "core/fit/fit_options.h"
#include "core/fit/segment_fitter.h"

namespace s4d::fit {

struct SegmentRange {
  int first = 0, last = 0;  // inclusive input frame indices
};

// The segments covering [first, last]: k frames each, `overlap` shared; a short tail
// (under half a segment) joins the last segment.
std::vector<SegmentRange> planSegments(int first, int last, int k, int overlap);

struct SequenceFitResult {
  int first = 0, last = -1;
  std::vector<SmplPose> poses;
  std::vector<Eigen::Vector3d> trans;
  std::vector<FitResult> segments;  // each segment's own result
  double seconds = 0;
};

// Throws InvalidArgument for a bad range, Cancelled when cancelled.
SequenceFitResult fitSequence(const FitInput& input, int first, int last, const FitOptions& options,
                              JobContext& job);

}  // namespace s4d::fit
