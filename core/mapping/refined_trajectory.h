#pragma once
// Accepting the trajectory check's refined poses. The check stores a traj.refined proposal per
// flagged frame (annotation_kinds.h, state "proposed"); the annotator accepts those of a frame
// range in ONE undoable step, which also closes their review items. The raw
// lidar_trajectory.txt is never modified (raw inputs stay as captured): the sensor trajectory
// the studio uses is the file's poses with the accepted refinements put in place of the given
// ones (refinedTrajectory), and it can be written as a new file in the same format for tools
// that read only files (`trajcheck --accept ... --write-trajectory FILE`).

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "core/model/pose.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"

namespace s4d::mapping {

struct RefinedPose {
  std::size_t frame = 0;  // LiDAR frame index (the proposal's key)
  TimedPose pose;         // sensor -> world as registered
  bool accepted = false;
};

// Every traj.refined entry of the project, ordered by frame. Throws FormatError naming the
// project file for an entry that is not the documented shape (missing or non-finite pose,
// a quaternion of zero length, a key that is not a frame index).
std::vector<RefinedPose> readRefinedPoses(ProjectStore& store);

struct AcceptRefinedResult {
  std::size_t accepted = 0;  // proposals in the range set to "accepted"
  std::size_t alreadyAccepted = 0;
};

// Pushes one macro command that sets state "accepted" on every proposed traj.refined of the
// frames first..last (inclusive) and state "done" on their review items
// (trajectoryReviewKey). Nothing is pushed when the range holds no proposal. Throws
// InvalidArgument when first > last.
AcceptRefinedResult acceptRefinedPoses(UndoStack& undo, ProjectStore& store, std::size_t first,
                                       std::size_t last);
// The same macro command, unpushed (for a caller that pushes through its own session); null
// when there is nothing to accept. `result` (may be null) receives the counts.
std::unique_ptr<Command> acceptRefinedPosesCommand(ProjectStore& store, std::size_t first,
                                                   std::size_t last,
                                                   AcceptRefinedResult* result = nullptr);

// `given` with the accepted refinements in place of the poses of their frames (times and
// frame ids stay the file's). Proposals that are not accepted, and frames beyond `given`,
// are ignored.
Trajectory refinedTrajectory(const Trajectory& given, const std::vector<RefinedPose>& refined);
// The same, reading the project.
Trajectory refinedTrajectory(const Trajectory& given, ProjectStore& store);

// "FROM:TO" (inclusive frame indices) -> {FROM, TO}; throws InvalidArgument otherwise.
std::pair<std::size_t, std::size_t> parseFrameRange(const std::string& text);

}  // namespace s4d::mapping
