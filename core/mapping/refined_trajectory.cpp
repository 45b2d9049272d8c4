#include "core/mapping/refined_trajectory.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <memory>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/mapping/trajectory_review.h"
#include "core/project/annotation_commands.h"
#include "core/project/annotation_kinds.h"
#include "core/project/macro_command.h"

namespace s4d::mapping {
namespace {

bool parseIndex(std::string_view text, std::size_t& out) {
  if (text.empty()) return false;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), out);
  return r.ec == std::errc() && r.ptr == text.data() + text.size();
}

RefinedPose parseEntry(const std::string& file, const AnnotationEntry& e) {
  const std::string where = std::string(annotation_kinds::kTrajRefined) + " '" + e.key + "'";
  RefinedPose r;
  if (!parseIndex(e.key, r.frame))
    throw FormatError(file, where + ": the key is not a frame index");
  const nlohmann::json j = nlohmann::json::parse(e.value, nullptr, false);
  if (!j.is_object() || !j.contains("pose") || !j["pose"].is_array() || j["pose"].size() != 7)
    throw FormatError(file, where + ": 'pose' is not 7 numbers [x, y, z, qx, qy, qz, qw]");
  double v[7];
  for (int i = 0; i < 7; ++i) {
    if (!j["pose"][i].is_number() || !std::isfinite(v[i] = j["pose"][i].get<double>()))
      throw FormatError(file, where + ": 'pose' holds a value that is not a finite number");
  }
  Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (!(q.norm() > 1e-9)) throw FormatError(file, where + ": the quaternion has zero length");
  r.pose.translation = {v[0], v[1], v[2]};
  r.pose.rotation = q.normalized();
  if (j.contains("time") && j["time"].is_number()) r.pose.time = j["time"].get<double>();
  if (j.contains("frame_id") && j["frame_id"].is_number_integer())
    r.pose.frameId = j["frame_id"].get<int>();
  r.accepted = j.value("state", std::string()) == "accepted";
  return r;
}

std::unique_ptr<Command> withState(const AnnotationEntry& e, const char* kind, const char* state) {
  nlohmann::json j = nlohmann::json::parse(e.value);
  j["state"] = state;
  return std::make_unique<SetAnnotationCommand>(kind, e.key, j.dump());
}

}  // namespace

std::vector<RefinedPose> readRefinedPoses(ProjectStore& store) {
  std::vector<RefinedPose> out;
  for (const AnnotationEntry& e : store.list(annotation_kinds::kTrajRefined))
    out.push_back(parseEntry(store.file().string(), e));
  std::sort(out.begin(), out.end(),
            [](const RefinedPose& a, const RefinedPose& b) { return a.frame < b.frame; });
  return out;
}

AcceptRefinedResult acceptRefinedPoses(UndoStack& undo, ProjectStore& store, std::size_t first,
                                       std::size_t last) {
  AcceptRefinedResult result;
  if (auto command = acceptRefinedPosesCommand(store, first, last, &result))
    undo.push(std::move(command));
  return result;
}

std::unique_ptr<Command> acceptRefinedPosesCommand(ProjectStore& store, std::size_t first,
                                                   std::size_t last, AcceptRefinedResult* out) {
  if (first > last)
    throw InvalidArgument("frame range " + std::to_string(first) + ":" + std::to_string(last) +
                          " is empty (FROM must not exceed TO)");
  AcceptRefinedResult result;
  std::vector<std::unique_ptr<Command>> children;
  const std::string file = store.file().string();
  for (const AnnotationEntry& e : store.list(annotation_kinds::kTrajRefined)) {
    const RefinedPose r = parseEntry(file, e);  // refuses a malformed entry before any change
    if (r.frame < first || r.frame > last) continue;
    if (r.accepted) {
      ++result.alreadyAccepted;
      continue;
    }
    ++result.accepted;
    children.push_back(withState(e, annotation_kinds::kTrajRefined, "accepted"));
    const std::string reviewKey = trajectoryReviewKey(r.frame);
    if (const auto item = store.get(annotation_kinds::kReviewItem, reviewKey)) {
      const nlohmann::json j = nlohmann::json::parse(*item, nullptr, false);
      if (j.is_object())
        children.push_back(
            withState({reviewKey, *item, {}}, annotation_kinds::kReviewItem, "done"));
    }
  }
  if (out) *out = result;
  if (children.empty()) return nullptr;
  return std::make_unique<MacroCommand>("Accept refined poses of frames " + std::to_string(first) +
                                            "-" + std::to_string(last) + " (" +
                                            std::to_string(result.accepted) + ")",
                                        std::move(children));
}

Trajectory refinedTrajectory(const Trajectory& given, const std::vector<RefinedPose>& refined) {
  Trajectory out = given;
  for (const RefinedPose& r : refined) {
    if (!r.accepted || r.frame >= out.size()) continue;
    out[r.frame].translation = r.pose.translation;
    out[r.frame].rotation = r.pose.rotation;
  }
  return out;
}

Trajectory refinedTrajectory(const Trajectory& given, ProjectStore& store) {
  return refinedTrajectory(given, readRefinedPoses(store));
}

std::pair<std::size_t, std::size_t> parseFrameRange(const std::string& text) {
  const auto colon = text.find(':');
  std::size_t a = 0, b = 0;
  if (colon == std::string::npos || !parseIndex(std::string_view(text).substr(0, colon), a) ||
      !parseIndex(std::string_view(text).substr(colon + 1), b))
    throw InvalidArgument("frame range '" + text + "' is not FROM:TO (frame indices)");
  if (a > b) throw InvalidArgument("frame range '" + text + "': FROM must not exceed TO");
  return {a, b};
}

}  // namespace s4d::mapping
