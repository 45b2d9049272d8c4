#include "core/track/project_tracks.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"

namespace s4d::track {
namespace {
using nlohmann::json;
namespace kinds = annotation_kinds;

std::string where(const char* kind, std::int64_t track, std::int64_t frame) {
  return std::string(kind) + " of track " + std::to_string(track) + " frame " +
         std::to_string(frame);
}

double finiteNumber(const json& v, const std::string& file, const std::string& what) {
  if (!v.is_number()) throw FormatError(file, what + ": not a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw FormatError(file, what + ": not finite");
  return x;
}

Detection parseBox(const FrameItem& item, const std::string& file) {
  const std::string what = where(kinds::kTrackBox, item.track, item.frame);
  const json j = json::parse(item.value, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw FormatError(file, what + ": not a JSON object");
  const auto box = j.find("box");
  if (box == j.end() || !box->is_array() || box->size() != 4)
    throw FormatError(file, what + ": box must hold 4 numbers");
  Detection d;
  d.frame = static_cast<int>(item.frame);
  d.trackId = static_cast<int>(item.track);
  d.box = {finiteNumber((*box)[0], file, what), finiteNumber((*box)[1], file, what),
           finiteNumber((*box)[2], file, what), finiteNumber((*box)[3], file, what)};
  if (const auto conf = j.find("conf"); conf != j.end())
    d.score = finiteNumber(*conf, file, what + " conf");
  if (const auto kp = j.find("keypoints"); kp != j.end()) {
    if (!kp->is_array() || kp->size() != kCocoJointCount)
      throw FormatError(file, what + ": keypoints must be 17 x [x, y, conf]");
    for (int k = 0; k < kCocoJointCount; ++k) {
      const json& p = (*kp)[k];
      if (!p.is_array() || p.size() != 3)
        throw FormatError(file, what + ": keypoint " + std::to_string(k) + " is not [x, y, conf]");
      d.keypoints[k] = {finiteNumber(p[0], file, what), finiteNumber(p[1], file, what),
                        finiteNumber(p[2], file, what)};
    }
    d.hasKeypoints = true;
  }
  return d;
}

}  // namespace

const char* trackFrameStateName(TrackFrameState state) {
  switch (state) {
    case TrackFrameState::kOccluded:
      return "occluded";
    case TrackFrameState::kOutside:
      return "outside";
    case TrackFrameState::kVisible:
      break;
  }
  return "visible";
}

TrackFrameState parseTrackFrameState(const std::string& name) {
  if (name == "visible") return TrackFrameState::kVisible;
  if (name == "occluded") return TrackFrameState::kOccluded;
  if (name == "outside") return TrackFrameState::kOutside;
  throw InvalidArgument("unknown track state '" + name + "' (visible, occluded or outside)");
}

ProjectTracks loadProjectTracks(ProjectStore& store) {
  const std::string file = store.file().string();
  ProjectTracks out;
  for (const std::int64_t track : store.tracks(kinds::kTrackBox)) {
    for (FrameItem& item : store.trackItems(kinds::kTrackBox, track)) {
      out.boxes.push_back(parseBox(item, file));
      out.values.push_back(std::move(item.value));
    }
  }
  for (const std::int64_t track : store.tracks(kinds::kTrackState)) {
    for (const FrameItem& item : store.trackItems(kinds::kTrackState, track)) {
      const std::string what = where(kinds::kTrackState, item.track, item.frame);
      const json j = json::parse(item.value, nullptr, false);
      if (j.is_discarded() || !j.is_object() || !j.contains("state") || !j["state"].is_string())
        throw FormatError(file, what + ": expected {\"state\": text}");
      try {
        const TrackFrameState s = parseTrackFrameState(j["state"].get<std::string>());
        if (s != TrackFrameState::kVisible)
          out.states[{static_cast<int>(item.track), static_cast<int>(item.frame)}] = s;
      } catch (const InvalidArgument& e) {
        throw FormatError(file, what + ": " + e.what());
      }
    }
  }
  if (const auto p = store.get(kinds::kPerformerTrack, "performer")) {
    const json j = json::parse(*p, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("track") ||
        !j["track"].is_number_integer())
      throw FormatError(file, "track.performer: expected {\"track\": id}");
    out.performer = j["track"].get<int>();
  }
  return out;
}

std::string trackBoxValue(const Detection& d, const std::string& source) {
  json j = {{"box", {d.box.x1, d.box.y1, d.box.x2, d.box.y2}}, {"conf", d.score}};
  if (!source.empty()) j["source"] = source;
  if (d.hasKeypoints) {
    json kp = json::array();
    for (const Keypoint2d& k : d.keypoints) kp.push_back({k.x, k.y, k.confidence});
    j["keypoints"] = std::move(kp);
  }
  return j.dump();
}

std::vector<std::vector<Detection>> boxesByFrame(const std::vector<Detection>& boxes,
                                                 std::size_t frameCount) {
  std::size_t n = frameCount;
  for (const Detection& d : boxes)
    if (d.frame >= 0) n = std::max(n, static_cast<std::size_t>(d.frame) + 1);
  std::vector<std::vector<Detection>> byFrame(n);
  for (const Detection& d : boxes)
    if (d.frame >= 0) byFrame[static_cast<std::size_t>(d.frame)].push_back(d);
  return byFrame;
}

}  // namespace s4d::track
