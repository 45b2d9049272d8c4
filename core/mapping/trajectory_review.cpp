#include "core/mapping/trajectory_review.h"

#include <algorithm>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/project/annotation_commands.h"
#include "core/project/annotation_kinds.h"
#include "core/project/macro_command.h"

namespace s4d::mapping {

namespace {

nlohmann::json poseJson(const Eigen::Isometry3d& t) {
  const Eigen::Quaterniond q(t.linear());
  const Eigen::Vector3d p = t.translation();
  return {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()};
}

}  // namespace

std::vector<StoredReviewItem> readReviewItems(ProjectStore& store) {
  std::vector<StoredReviewItem> items;
  for (const AnnotationEntry& e : store.list(annotation_kinds::kReviewItem)) {
    const auto j = nlohmann::json::parse(e.value, nullptr, false);
    if (!j.is_object() || !j.contains("frame") || !j["frame"].is_number_integer()) continue;
    StoredReviewItem item;
    item.key = e.key;
    item.frame = j["frame"].get<int>();
    if (item.frame < 0) continue;
    if (j.contains("problem") && j["problem"].is_string()) item.problem = j["problem"];
    item.state =
        j.contains("state") && j["state"].is_string() ? j["state"].get<std::string>() : "open";
    items.push_back(std::move(item));
  }
  std::sort(items.begin(), items.end(),
            [](const StoredReviewItem& a, const StoredReviewItem& b) { return a.frame < b.frame; });
  return items;
}

std::string trajectoryReviewKey(std::size_t frame) {
  return "trajcheck/" + std::to_string(frame);
}

std::unique_ptr<Command> trajectoryReviewCommand(const TrajectoryCheckResult& result) {
  std::vector<std::unique_ptr<Command>> children;
  std::size_t frames = 0;
  for (const FrameCheck& f : result.frames) {
    if (!f.flagged) continue;
    ++frames;
    const nlohmann::json item = {{"frame", f.frame}, {"problem", f.problem}, {"state", "open"}};
    children.push_back(std::make_unique<SetAnnotationCommand>(
        annotation_kinds::kReviewItem, trajectoryReviewKey(f.frame), item.dump()));
    const nlohmann::json refined = {{"frame", f.frame},
                                    {"frame_id", f.frameId},
                                    {"time", f.time},
                                    {"pose", poseJson(f.registered)},
                                    {"given", poseJson(f.given)},
                                    {"translation_error", f.translationError},
                                    {"rotation_error_deg", f.rotationErrorDeg},
                                    {"state", "proposed"}};
    children.push_back(std::make_unique<SetAnnotationCommand>(
        annotation_kinds::kTrajRefined, std::to_string(f.frame), refined.dump()));
  }
  if (frames == 0) return nullptr;
  return std::make_unique<MacroCommand>(
      "Trajectory check: " + std::to_string(frames) + " frames to review", std::move(children));
}

std::size_t addTrajectoryReview(UndoStack& undo, const TrajectoryCheckResult& result) {
  auto command = trajectoryReviewCommand(result);
  if (!command) return 0;
  undo.push(std::move(command));
  return result.flaggedCount();
}

}  // namespace s4d::mapping
