#include "core/track/track_commands.h"

#include <cmath>
#include <map>

#include <nlohmann/json.hpp>

#include "core/project/annotation_commands.h"
#include "core/project/annotation_kinds.h"
#include "core/project/macro_command.h"
#include "core/project/undo_stack.h"
#include "core/track/track_set.h"

namespace s4d::track {
namespace {
using nlohmann::json;
namespace kinds = annotation_kinds;
using Key = std::pair<int, int>;  // track, frame

bool sameDetection(const Detection& a, const Detection& b) {
  if (a.box.x1 != b.box.x1 || a.box.y1 != b.box.y1 || a.box.x2 != b.box.x2 ||
      a.box.y2 != b.box.y2 || a.score != b.score || a.hasKeypoints != b.hasKeypoints)
    return false;
  if (!a.hasKeypoints) return true;
  for (int k = 0; k < kCocoJointCount; ++k) {
    const Keypoint2d &p = a.keypoints[k], &q = b.keypoints[k];
    if (p.x != q.x || p.y != q.y || p.confidence != q.confidence) return false;
  }
  return true;
}

// The stored JSON of `old` with the box, conf (and keypoints, when given) of `d`: members
// this code does not know survive an adjustment.
std::string adjustedValue(const std::string& old, const Detection& d, const std::string& source) {
  json j = json::parse(old);
  const json fresh = json::parse(trackBoxValue(d, source));
  for (const auto& [name, value] : fresh.items()) j[name] = value;
  return j.dump();
}

TrackCommand refused(std::string why) {
  return {nullptr, std::move(why)};
}

struct Diff {
  std::unique_ptr<MacroCommand> macro;
  int changed = 0;
  std::string problem;  // set when refused
};

Diff diffBoxes(const ProjectTracks& current, const std::vector<Detection>& edited,
               const std::string& text, const std::string& source) {
  Diff out;
  std::map<Key, int> cur;
  std::map<int, std::vector<int>> curByFrame;
  for (std::size_t i = 0; i < current.boxes.size(); ++i) {
    const Detection& d = current.boxes[i];
    cur[{d.trackId, d.frame}] = static_cast<int>(i);
    curByFrame[d.frame].push_back(static_cast<int>(i));
  }
  std::map<Key, const Detection*> next;
  for (const Detection& d : edited) {
    if (d.trackId < 0) continue;
    if (d.frame < 0) {
      out.problem = "frame " + std::to_string(d.frame) + " is not a video frame";
      return out;
    }
    if (!next.emplace(Key{d.trackId, d.frame}, &d).second) {
      out.problem = "track " + std::to_string(d.trackId) + " would have two boxes on frame " +
                    std::to_string(d.frame);
      return out;
    }
  }
  out.macro = std::make_unique<MacroCommand>(text);
  for (const auto& [key, index] : cur) {
    if (next.count(key)) continue;
    out.macro->add(std::make_unique<SetFrameItemCommand>(kinds::kTrackBox, key.first, key.second,
                                                         std::nullopt, text));
    ++out.changed;
  }
  for (const auto& [key, d] : next) {
    const auto here = cur.find(key);
    if (here != cur.end() && sameDetection(current.boxes[std::size_t(here->second)], *d)) continue;
    std::string value;
    if (here != cur.end()) {
      value = adjustedValue(current.values[std::size_t(here->second)], *d, source);
    } else {
      // A box moved to another ID keeps its stored JSON (source, unknown members).
      if (const auto sameFrame = curByFrame.find(key.second); sameFrame != curByFrame.end()) {
        for (const int i : sameFrame->second) {
          if (sameDetection(current.boxes[std::size_t(i)], *d)) {
            value = current.values[std::size_t(i)];
            break;
          }
        }
      }
      if (value.empty()) value = trackBoxValue(*d, source);
    }
    out.macro->add(std::make_unique<SetFrameItemCommand>(kinds::kTrackBox, key.first, key.second,
                                                         std::move(value), text));
    ++out.changed;
  }
  return out;
}

std::unique_ptr<Command> performerChild(std::optional<int> id, const std::string& text) {
  std::optional<std::string> value;
  if (id) value = json{{"track", *id}}.dump();
  return std::make_unique<SetAnnotationCommand>(kinds::kPerformerTrack, "performer", value, text);
}

std::string plural(int n, const char* what) {
  const std::string word(what);
  const char* suffix = n == 1 ? "" : (word.back() == 'x' ? "es" : "s");  // boxes
  return std::to_string(n) + " " + word + suffix;
}

// Wraps an edit result: refused edits pass their explanation on.
TrackCommand fromEdit(const ProjectTracks& current, const TrackEditResult& edit,
                      const std::string& text, const std::string& source = "manual",
                      std::unique_ptr<Command> extra = nullptr) {
  if (!edit.applied) return refused(edit.explanation);
  Diff diff = diffBoxes(current, edit.tracks, text, source);
  if (!diff.problem.empty()) return refused(diff.problem);
  if (extra) diff.macro->add(std::move(extra));
  if (diff.macro->size() == 0) return refused("nothing to change");
  return {std::move(diff.macro), edit.explanation};
}

bool hasTrack(const ProjectTracks& current, int id) {
  for (const Detection& d : current.boxes)
    if (d.trackId == id) return true;
  return false;
}

}  // namespace

TrackCommand trackSetCommand(const ProjectTracks& current, const std::vector<Detection>& edited,
                             const std::string& text, const std::string& source) {
  Diff diff = diffBoxes(current, edited, text, source);
  if (!diff.problem.empty()) return refused(diff.problem);
  if (diff.changed == 0) return refused("nothing to change");
  return {std::move(diff.macro), text + ": " + plural(diff.changed, "box") + " changed"};
}

TrackCommand importTracksCommand(const ProjectTracks& current,
                                 const std::vector<Detection>& tracked) {
  std::vector<Detection> boxes;
  boxes.reserve(tracked.size());
  std::map<Key, bool> seen;
  int nextId = nextFreeTrackId(tracked), renamed = 0;
  for (const Detection& d : tracked) {
    if (d.trackId < 0) continue;
    boxes.push_back(d);
    if (!seen.emplace(Key{d.trackId, d.frame}, true).second) {
      boxes.back().trackId = nextId++;
      ++renamed;
    }
  }
  if (boxes.empty()) return refused("no tracked boxes to import");
  const std::string text = "Import " + plural(int(boxes.size()), "tracked box");
  Diff diff = diffBoxes(current, boxes, text, "detector");
  if (!diff.problem.empty()) return refused(diff.problem);
  if (diff.changed == 0) return refused("the project already holds these tracks");
  std::string explanation = text;
  if (renamed) explanation += " (" + plural(renamed, "duplicate") + " given fresh IDs)";
  return {std::move(diff.macro), explanation};
}

TrackCommand mergeTracksCommand(const ProjectTracks& current, int keepId, int otherId) {
  const TrackEditResult edit = mergeTracks(current.boxes, keepId, otherId);
  const std::string text =
      "Merge track " + std::to_string(otherId) + " into " + std::to_string(keepId);
  std::unique_ptr<Command> follow;
  if (current.performer == otherId) follow = performerChild(keepId, text);
  return fromEdit(current, edit, text, "manual", std::move(follow));
}

TrackCommand acceptJoinCommand(const ProjectTracks& current, const JoinHint& hint) {
  return mergeTracksCommand(current, hint.endingId, hint.startingId);
}

TrackCommand splitTrackCommand(const ProjectTracks& current, int id, int frame, int newId) {
  const TrackEditResult edit = splitTrack(current.boxes, id, frame, newId);
  return fromEdit(current, edit,
                  "Split track " + std::to_string(id) + " at frame " + std::to_string(frame));
}

TrackCommand reassignTrackCommand(const ProjectTracks& current, int id, int newId, int frame,
                                  ReassignScope scope) {
  const TrackEditResult edit = reassignTrackId(current.boxes, id, newId, frame, scope);
  return fromEdit(current, edit,
                  "Give track " + std::to_string(id) + " ID " + std::to_string(newId) +
                      (scope == ReassignScope::kOneFrame ? " on frame " : " from frame ") +
                      std::to_string(frame));
}

TrackCommand deleteTrackCommand(const ProjectTracks& current, int id, int firstFrame,
                                int lastFrame) {
  const TrackEditResult edit = deleteTrack(current.boxes, id, firstFrame, lastFrame);
  const bool whole = edit.applied && !hasTrack(ProjectTracks{edit.tracks, {}, {}, {}}, id);
  const std::string text = whole
                               ? "Delete track " + std::to_string(id)
                               : "Delete frames " + std::to_string(firstFrame) + "-" +
                                     std::to_string(lastFrame) + " of track " + std::to_string(id);
  std::unique_ptr<Command> unmark;
  if (whole && current.performer == id) unmark = performerChild(std::nullopt, text);
  return fromEdit(current, edit, text, "manual", std::move(unmark));
}

TrackCommand interpolateTrackCommand(const ProjectTracks& current, int id, int firstFrame,
                                     int lastFrame, int maxGap) {
  const TrackEditResult edit =
      interpolateTrack(current.boxes, id, firstFrame, lastFrame, maxGap, 0.0);
  return fromEdit(current, edit, "Interpolate track " + std::to_string(id), "interpolated");
}

TrackCommand setTrackBoxCommand(const ProjectTracks& current, int id, int frame, const Box2d& box) {
  if (id < 0) return refused("a track ID must not be negative");
  if (frame < 0) return refused("frame " + std::to_string(frame) + " is not a video frame");
  for (const double v : {box.x1, box.y1, box.x2, box.y2})
    if (!std::isfinite(v)) return refused("the box has a coordinate that is not a number");
  if (box.x2 <= box.x1 || box.y2 <= box.y1)
    return refused("the box is empty (its right or bottom edge is not past its left or top)");
  std::vector<Detection> edited = current.boxes;
  bool adjusted = false;
  for (Detection& d : edited) {
    if (d.trackId == id && d.frame == frame) {
      d.box = box;
      d.score = 1.0;
      adjusted = true;
    }
  }
  if (!adjusted) {
    Detection d;
    d.frame = frame;
    d.trackId = id;
    d.box = box;
    d.score = 1.0;
    edited.push_back(d);
  }
  const std::string text = std::string(adjusted ? "Adjust" : "Add") + " the box of track " +
                           std::to_string(id) + " on frame " + std::to_string(frame);
  Diff diff = diffBoxes(current, edited, text, "manual");
  if (!diff.problem.empty()) return refused(diff.problem);
  if (diff.changed == 0) return refused("the box is already there");
  return {std::move(diff.macro), text};
}

TrackCommand markTrackRangeCommand(const ProjectTracks& current, int id, int firstFrame,
                                   int lastFrame, TrackFrameState state) {
  if (id < 0) return refused("a track ID must not be negative");
  if (firstFrame < 0 || lastFrame < firstFrame)
    return refused("frames " + std::to_string(firstFrame) + "-" + std::to_string(lastFrame) +
                   " are not a range of video frames");
  const std::string text = std::string("Mark frames ") + std::to_string(firstFrame) + "-" +
                           std::to_string(lastFrame) + " of track " + std::to_string(id) + " " +
                           trackFrameStateName(state);
  auto macro = std::make_unique<MacroCommand>(text);
  if (state == TrackFrameState::kOutside) {
    const TrackEditResult cut = deleteTrack(current.boxes, id, firstFrame, lastFrame);
    if (cut.applied) {
      Diff diff = diffBoxes(current, cut.tracks, text, "manual");
      if (diff.macro) macro = std::move(diff.macro);
    }
  }
  const std::optional<std::string> value =
      state == TrackFrameState::kVisible
          ? std::nullopt
          : std::optional<std::string>(json{{"state", trackFrameStateName(state)}}.dump());
  int marked = 0;
  for (int f = firstFrame; f <= lastFrame; ++f) {
    const auto it = current.states.find({id, f});
    const TrackFrameState now = it == current.states.end() ? TrackFrameState::kVisible : it->second;
    if (now == state) continue;
    macro->add(std::make_unique<SetFrameItemCommand>(kinds::kTrackState, id, f, value, text));
    ++marked;
  }
  if (macro->size() == 0)
    return refused("those frames are already " + std::string(trackFrameStateName(state)));
  return {std::move(macro), text + " (" + plural(marked, "frame") + ")"};
}

TrackCommand setPerformerCommand(const ProjectTracks& current, std::optional<int> id) {
  if (current.performer == id)
    return refused(id ? "track " + std::to_string(*id) + " is already the performer"
                      : "no track is marked as the performer");
  if (id && !hasTrack(current, *id)) return refused("track " + std::to_string(*id) + " has no box");
  const std::string text =
      id ? "Mark track " + std::to_string(*id) + " as the performer" : "Clear the performer mark";
  auto macro = std::make_unique<MacroCommand>(text);
  macro->add(performerChild(id, text));
  return {std::move(macro), text};
}

bool pushTrackCommand(UndoStack& undo, TrackCommand& command) {
  if (!command.ok()) return false;
  undo.push(std::move(command.command));
  return true;
}

}  // namespace s4d::track
