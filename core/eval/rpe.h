#pragma once
// Relative pose error (RPE) as evo's metrics.RPE defines it, on associated trajectories:
//   for each pose pair (i, j):  Q = ref_i^-1 ref_j,  P = est_i^-1 est_j,  E = Q^-1 P
// and the error of E per pose_error.h (translation part: ||t(E)||).
// Pairs (evo filters.py), found on the ESTIMATE's poses unless pairsFromReference:
//   frames, consecutive: ids 0, d, 2d, ... paired neighbour to neighbour
//   frames, all pairs:   (i, i + d) for every i
//   metres, consecutive: ids where the path travelled since the last id reaches d
//   metres, all pairs:   for each i the j > i whose path length from i is nearest to d,
//                        kept when within d * relativeDeltaTolerance

#include <cstddef>
#include <utility>
#include <vector>

#include "core/eval/pose_error.h"
#include "core/eval/statistics.h"
#include "core/eval/trajectory_alignment.h"
#include "core/model/pose.h"

namespace s4d::eval {

enum class DeltaUnit { Frames, Meters };

struct RpeOptions {
  PoseRelation relation = PoseRelation::TranslationPart;
  double delta = 1.0;  // frames (a positive integer) or metres of travelled path
  DeltaUnit unit = DeltaUnit::Frames;
  double relativeDeltaTolerance = 0.1;  // all-pairs path mode only (evo --delta_tol)
  bool allPairs = false;
  bool pairsFromReference = false;  // evo --pairs_from_reference
  AlignmentOptions alignment;
};

using PosePairs = std::vector<std::pair<std::size_t, std::size_t>>;

struct RpeResult {
  std::vector<double> errors;  // one per pair
  PosePairs pairs;
  ErrorStatistics statistics;
  Similarity3 alignment;
};

// The pose pairs alone (evo id_pairs_from_delta). Throws InvalidArgument on a bad delta.
PosePairs findPosePairs(const Trajectory& poses, const RpeOptions& options);

// Throws InvalidArgument when the trajectories differ in length or no pair is found
// ("delta = ... produced an empty index list", as evo).
RpeResult computeRpe(const Trajectory& reference, Trajectory estimate,
                     const RpeOptions& options = {});

}  // namespace s4d::eval
