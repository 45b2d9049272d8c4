#pragma once
// Pairs the poses of two timestamped trajectories by time, as evo's
// sync.associate_trajectories (nearest_time) does: each pose of the SHORTER trajectory is
// matched with the nearest-in-time pose of the longer one (ties: the earlier pose), where
// the estimate's times are shifted by `estimateTimeOffset`; a match is kept when the time
// difference is at most `maxTimeDifference`. A long pose can be matched twice, as in evo.

#include <cstddef>
#include <vector>

#include "core/model/pose.h"

namespace s4d::eval {

struct AssociationOptions {
  double maxTimeDifference = 0.01;  // seconds (evo --t_max_diff)
  double estimateTimeOffset = 0.0;  // seconds added to the estimate's times (evo --t_offset)
};

struct AssociatedTrajectories {
  Trajectory reference;  // the matched poses, in matching order
  Trajectory estimate;
  std::vector<std::size_t> referenceIndices;  // into the input trajectories
  std::vector<std::size_t> estimateIndices;
};

// Throws InvalidArgument when nothing matches (evo's SyncException), naming the options.
AssociatedTrajectories associateByTime(const Trajectory& reference, const Trajectory& estimate,
                                       const AssociationOptions& options = {});

}  // namespace s4d::eval
