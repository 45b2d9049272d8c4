#pragma once
// Track edits as undoable project commands. Each builder takes the project's tracks as
// loaded (project_tracks.h), runs the pure edit (track_edits.h) and returns ONE command
// (a MacroCommand of frame-item and annotation sets) that writes only the boxes the edit
// changes, each remembering what was there, so undo restores exactly those. Stored in the
// project's history like any annotation command: undo survives reopening the project.
//
// A refused edit returns no command and the explanation; nothing is changed. Push the
// command on the project's UndoStack (pushTrackCommand).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/project/command.h"
#include "core/track/join_hints.h"
#include "core/track/project_tracks.h"
#include "core/track/track_edits.h"

namespace s4d {
class UndoStack;
}

namespace s4d::track {

struct TrackCommand {
  std::unique_ptr<Command> command;  // null when refused
  std::string explanation;           // why it was refused, or what it does
  bool ok() const { return command != nullptr; }
};

// The command that turns the project's boxes into `edited` (a whole track set: boxes absent
// from it are deleted, untracked ones ignored). Boxes that stay, or move to another ID on the
// same frame unchanged, keep their stored JSON; new or changed ones get `source`. Refused
// when `edited` has two boxes of one track on one frame, or changes nothing.
TrackCommand trackSetCommand(const ProjectTracks& current, const std::vector<Detection>& edited,
                             const std::string& text, const std::string& source = "manual");

// The initial import of tracker output (or any tracked detections) as source "detector":
// replaces the project's boxes in one step. Untracked boxes are left out; a second box of
// one ID on one frame gets a fresh ID (the project holds one box per track and frame).
TrackCommand importTracksCommand(const ProjectTracks& current,
                                 const std::vector<Detection>& tracked);

// Moves `otherId` into `keepId` (refused when both have a box on one frame); the performer
// mark follows when it was on `otherId`.
TrackCommand mergeTracksCommand(const ProjectTracks& current, int keepId, int otherId);
// A join suggestion accepted = the starting track merged into the ending one.
TrackCommand acceptJoinCommand(const ProjectTracks& current, const JoinHint& hint);

// Boxes of `id` from `frame` on become a new track (`newId`, -1 = next free ID).
TrackCommand splitTrackCommand(const ProjectTracks& current, int id, int frame, int newId = -1);

TrackCommand reassignTrackCommand(const ProjectTracks& current, int id, int newId, int frame,
                                  ReassignScope scope);

// Deletes the boxes of `id` on firstFrame..lastFrame (all of them by default). Deleting a
// whole track that is the performer also removes the performer mark.
TrackCommand deleteTrackCommand(const ProjectTracks& current, int id,
                                int firstFrame = -2147483647 - 1, int lastFrame = 2147483647);

// Fills missing frames between the boxes of `id` in the range (source "interpolated").
TrackCommand interpolateTrackCommand(const ProjectTracks& current, int id,
                                     int firstFrame = -2147483647 - 1, int lastFrame = 2147483647,
                                     int maxGap = 1000000);

// Adds or adjusts the box of `id` on `frame` by hand (source "manual", conf 1); an adjusted
// box keeps its keypoints. Refused for a non-finite or empty box or a negative id / frame.
TrackCommand setTrackBoxCommand(const ProjectTracks& current, int id, int frame, const Box2d& box);

// Marks frames firstFrame..lastFrame of `id` occluded, outside (which also deletes the
// track's boxes there: a person out of the image has none) or visible again (clears marks).
TrackCommand markTrackRangeCommand(const ProjectTracks& current, int id, int firstFrame,
                                   int lastFrame, TrackFrameState state);

// Sets (or with nullopt clears) the performer mark; refused for a track with no box.
TrackCommand setPerformerCommand(const ProjectTracks& current, std::optional<int> id);

// Pushes an accepted command on `undo` and returns true; returns false for a refused one.
bool pushTrackCommand(UndoStack& undo, TrackCommand& command);

}  // namespace s4d::track
