// `--headless trajcheck SEQ [--threshold M] [--rotation-threshold DEG] [--stride N]
// [--method gicp|ndt|icp] [--project FILE] [--json]`: scan-to-map registration of each frame
// against the map built so far; frames whose given pose disagrees are listed and, with
// --project, become review items (one undoable step). `--accept FROM:TO --project FILE`
// accepts the stored refined poses of that frame range instead (one undoable step).
#include <filesystem>
#include <iomanip>
#include <ostream>

#include <nlohmann/json.hpp>

#include "core/base/json_text.h"
#include "core/commands/args.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/formats/trajectory_io.h"
#include "core/mapping/map_input.h"
#include "core/mapping/refined_trajectory.h"
#include "core/mapping/trajectory_check.h"
#include "core/mapping/trajectory_review.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"

namespace s4d::cli {
namespace {

namespace fs = std::filesystem;

const char* kUsage =
    "trajcheck SEQ [--threshold M] [--rotation-threshold DEG] [--stride N]\n"
    "              [--method gicp|ndt|icp] [--project FILE] [--json]\n"
    "trajcheck SEQ --accept FROM:TO --project FILE [--write-trajectory FILE] [--json]\n"
    "  Registers every --stride-th LiDAR frame (default 1; voxel 0.2 m) against the map of\n"
    "  the frames before it (0.1 m voxels), starting from its pose in lidar_trajectory.txt,\n"
    "  and reports how far the given pose is from the registered one. Frames above\n"
    "  --threshold (default 0.1 m) or --rotation-threshold (default 1 deg), or whose\n"
    "  registration fails, are flagged. --project FILE (created when missing) receives one\n"
    "  undoable step: a review.item and a traj.refined proposal per flagged frame.\n"
    "  --accept FROM:TO (inclusive frame indices) accepts the proposals of those frames and\n"
    "  closes their review items, one undoable step; lidar_trajectory.txt is never changed:\n"
    "  the studio applies accepted poses from the project, and --write-trajectory FILE\n"
    "  writes the refined trajectory in the lidar_trajectory.txt format.";

int runAccept(CommandContext& ctx, const ArgParser& args) {
  if (!args.has("project")) throw UsageError("--accept needs --project FILE");
  std::pair<std::size_t, std::size_t> range;
  try {
    range = mapping::parseFrameRange(args.get("accept"));
  } catch (const InvalidArgument& e) {
    throw UsageError(e.what());
  }
  const fs::path seq = args.positional()[0];
  const fs::path projectFile = args.get("project");
  if (!fs::is_regular_file(projectFile))
    throw FormatError(projectFile.string(), "no such project (run trajcheck --project first)");
  ProjectOpenOptions open;
  open.sequencePath = fs::absolute(seq).string();
  ProjectStore store(projectFile, open);
  UndoStack undo(store);
  const mapping::AcceptRefinedResult r =
      mapping::acceptRefinedPoses(undo, store, range.first, range.second);
  std::string written;
  if (args.has("write-trajectory")) {
    const fs::path given = seq / "lidar_data" / "lidar_trajectory.txt";
    if (!fs::is_regular_file(given)) throw FormatError(given.string(), "no LiDAR trajectory");
    written = args.get("write-trajectory");
    writeSloperTrajectory(written, mapping::refinedTrajectory(readSloperTrajectory(given), store));
  }
  if (args.has("json")) {
    nlohmann::json j = {{"project", projectFile.string()},
                        {"first", range.first},
                        {"last", range.second},
                        {"accepted", r.accepted},
                        {"already_accepted", r.alreadyAccepted}};
    if (!written.empty()) j["trajectory_out"] = written;
    ctx.out << jsonText(j, 2) << "\n";
    return kExitOk;
  }
  ctx.out << r.accepted << " refined poses accepted in frames " << range.first << "-"
          << range.second << " (" << r.alreadyAccepted << " already accepted)\n";
  if (!written.empty()) ctx.out << "wrote " << written << "\n";
  return kExitOk;
}

int runTrajcheck(CommandContext& ctx) {
  ArgParser args;
  args.option("threshold").option("rotation-threshold").option("stride").option("method");
  args.option("project").option("accept").option("write-trajectory").flag("json");
  args.parse(ctx.args, 1, 1);
  if (args.has("accept")) return runAccept(ctx, args);
  mapping::TrajectoryCheckOptions options;
  try {
    options.translationThreshold = args.getDouble("threshold", options.translationThreshold);
    options.rotationThresholdDeg =
        args.getDouble("rotation-threshold", options.rotationThresholdDeg);
    options.stride = static_cast<int>(args.getInt("stride", options.stride));
    if (args.has("method"))
      options.registration.method = mapping::parseRegistrationMethod(args.get("method"));
    options.check();
  } catch (const UsageError&) {
    throw;
  } catch (const InvalidArgument& e) {
    throw UsageError(e.what());
  }
  const fs::path seq = args.positional()[0];
  const mapping::MapInput input = mapping::openSequenceMapInput(seq);
  const mapping::TrajectoryCheckResult result = mapping::checkTrajectory(input, options, ctx.job);
  std::size_t written = 0;
  if (args.has("project")) {
    ProjectOpenOptions open;
    open.sequencePath = fs::absolute(seq).string();
    ProjectStore store(args.get("project"), open);
    UndoStack undo(store);
    written = mapping::addTrajectoryReview(undo, result);
  }
  if (args.has("json")) {
    nlohmann::json frames = nlohmann::json::array(), flagged = nlohmann::json::array();
    for (const auto& f : result.frames) {
      frames.push_back({{"frame", f.frame},
                        {"frame_id", f.frameId},
                        {"time", f.time},
                        {"translation_error", f.translationError},
                        {"rotation_error_deg", f.rotationErrorDeg},
                        {"fitness", f.fitness},
                        {"converged", f.converged},
                        {"flagged", f.flagged}});
      if (f.flagged) flagged.push_back(f.frame);
    }
    nlohmann::json j = {{"sequence", seq.string()},
                        {"frames_checked", result.frames.size()},
                        {"flagged", flagged},
                        {"review_items_written", written},
                        {"threshold", options.translationThreshold},
                        {"rotation_threshold_deg", options.rotationThresholdDeg},
                        {"seconds", result.seconds},
                        {"frames", frames}};
    ctx.out << jsonText(j, 2) << "\n";
    return kExitOk;
  }
  ctx.out << result.frames.size() << " frames checked, " << result.flaggedCount() << " flagged\n";
  for (const auto& f : result.frames)
    if (f.flagged)
      ctx.out << "frame " << f.frame << " (t=" << std::fixed << std::setprecision(3) << f.time
              << "): " << f.problem << "\n";
  if (args.has("project"))
    ctx.out << written << " review items written to " << args.get("project") << "\n";
  return kExitOk;
}

}  // namespace

void registerTrajcheckCommand() {
  registerCommand({"trajcheck", "check the LiDAR trajectory by scan-to-map registration", kUsage,
                   &runTrajcheck});
}

}  // namespace s4d::cli
