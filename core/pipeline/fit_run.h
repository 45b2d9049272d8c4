#pragma once
// One fit of a range of label frames, as both faces run it (`fit`, the Fit dock's worker):
// the joint fit (or the per-frame ICP baseline) of frames first..last of an input whose
// human-point edits are already applied, and one record per segment, ready to store, with
// its errors against the truth when there is one. Qt-free.

#include <string>
#include <vector>

#include "core/base/job.h"
#include "core/fit/fit_input.h"
#include "core/fit/fit_options.h"
#include "core/fit/sequence_fitter.h"
#include "core/pipeline/fit_records.h"

namespace s4d::pipeline {

struct FitRunRequest {
  int first = 0, last = -1;      // input frames, inclusive
  std::string method = "joint";  // "joint" or "icp"
  fit::FitOptions options;
  std::string fingerprint;            // fitInputFingerprint when the request was made
  const SmplMotion* truth = nullptr;  // one row per input frame (ground_truth), may be null
};

struct FitRun {
  fit::SequenceFitResult fit;      // the joined motion (first..last) and each segment's result
  std::vector<FitRecord> records;  // one per segment, in order
  int failedSegments() const;
};

// Throws InvalidArgument for a range outside the input or an unknown method, Cancelled when
// cancelled. A segment whose solve failed is a record in state "failed", not an exception.
FitRun runFit(const fit::FitInput& input, const FitRunRequest& request, JobContext& job);

}  // namespace s4d::pipeline
