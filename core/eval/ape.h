#pragma once
// Absolute pose error (APE / ATE) as evo's metrics.APE defines it, on two trajectories
// already associated (same length, pose i of one belongs to pose i of the other):
//   translation part: e_i = || t_est,i - t_ref,i ||
//   other relations:  E_i = est_i^-1 * ref_i, then pose_error.h
// after the estimate is aligned to the reference (trajectory_alignment.h).

#include <vector>

#include "core/eval/pose_error.h"
#include "core/eval/statistics.h"
#include "core/eval/trajectory_alignment.h"
#include "core/model/pose.h"

namespace s4d::eval {

struct ApeOptions {
  PoseRelation relation = PoseRelation::TranslationPart;
  AlignmentOptions alignment;  // none by default, as evo without -a/-s
};

struct ApeResult {
  std::vector<double> errors;  // one per pose
  ErrorStatistics statistics;
  Similarity3 alignment;  // what was applied to the estimate
};

// Throws InvalidArgument when the trajectories are empty or differ in length.
ApeResult computeApe(const Trajectory& reference, Trajectory estimate,
                     const ApeOptions& options = {});

}  // namespace s4d::eval
