#pragma once
// Puts the frames the trajectory check flagged into a project as review items (and their
// registered poses as traj.refined proposals), all in ONE undoable step.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "core/mapping/trajectory_check.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"

namespace s4d::mapping {

// Key of the review item of a flagged frame: "trajcheck/<frame index>" (also the traj.refined
// key is "<frame index>").
std::string trajectoryReviewKey(std::size_t frame);

// A stored review.item (annotation_kinds.h): a frame someone (the trajectory check) asked a
// person to look at.
struct StoredReviewItem {
  std::string key;
  int frame = -1;
  std::string problem, state;  // state "open" or "done"
};
// Every review.item with a frame, in frame order; unreadable entries are skipped.
std::vector<StoredReviewItem> readReviewItems(ProjectStore& store);

// Pushes one macro command that sets, for every flagged frame, review.item
// {"frame", "problem", "state": "open"} and traj.refined (annotation_kinds.h). Returns the
// number of frames written; nothing is pushed when none is flagged.
std::size_t addTrajectoryReview(UndoStack& undo, const TrajectoryCheckResult& result);
// The same macro command, unpushed (for a caller that pushes through its own session);
// null when no frame is flagged.
std::unique_ptr<Command> trajectoryReviewCommand(const TrajectoryCheckResult& result);

}  // namespace s4d::mapping
