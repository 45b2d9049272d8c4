// `--headless make-labels SEQ [--project FILE] [--out FILE] [--model NPZ] [--resegment]
// [--force] [--json]`: the labels skeleton of a raw capture (capture_labels.h), so fit, export
// and eval run on it.
#include <filesystem>
#include <ostream>

#include <nlohmann/json.hpp>

#include "core/base/json_text.h"
#include "core/commands/args.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/pipeline/capture_labels.h"
#include "core/project/project_store.h"
#include "core/sequence/sequence_layout.h"

namespace s4d::cli {
namespace {

namespace fs = std::filesystem;

const char* kUsage =
    "make-labels SEQ [--project FILE] [--out FILE] [--model NPZ] [--resegment] [--force]\n"
    "            [--json]\n"
    "  Writes SEQ/<seq>_labels.pkl (or --out) for a raw capture: frame_num = the LiDAR frames\n"
    "  the IMU motion (mocap_data/*.npz from bvh2smpl) covers; first_person lidar_traj = the\n"
    "  trajectory with the project's accepted refined poses; second_person pose/mocap_trans =\n"
    "  the IMU motion at the mocap frame nearest each LiDAR frame under the project's sync.clock\n"
    "  (mocap) and placed in the LiDAR world by its calib.imu_world R_WI; point_clouds = the\n"
    "  performer's points from SEQ/<seq>_human_points.json, or segmented now and written there\n"
    "  (--resegment: always). The project is SEQ/<seq>.s4dproj when it exists, or --project\n"
    "  FILE; without one (or without sync / R_WI in it) the IMU starts with the first LiDAR\n"
    "  frame in its own frame, and the notes say so. Run it again (--force) after the sync or\n"
    "  the calibration changed. --model: SMPL-layout body model (default: procedural).";

int runMakeLabels(CommandContext& ctx) {
  ArgParser args;
  args.option("project").option("out").option("model");
  args.flag("resegment").flag("force").flag("json");
  args.parse(ctx.args, 1, 1);
  pipeline::CaptureLabelsRequest request;
  request.sequence = args.positional()[0];
  if (args.has("out")) request.out = args.get("out");
  if (args.has("model")) request.modelNpz = args.get("model");
  request.resegment = args.has("resegment");
  request.overwrite = args.has("force");
  // An existing output without --force: OutputExists from the pipeline, a usage error.
  const fs::path projectFile = args.has("project")
                                   ? fs::path(args.get("project"))
                                   : discoverSequence(request.sequence).defaultProjectFile();
  const bool withProject = fs::is_regular_file(projectFile);
  if (args.has("project") && !withProject)
    throw FormatError(projectFile.string(), "no such project file");
  if (withProject) {
    ProjectOpenOptions open;
    open.createIfMissing = false;
    ProjectStore store(projectFile, open);
    pipeline::readProjectInputs(store, request);
  }
  const pipeline::CaptureLabelsOutcome o = pipeline::writeCaptureLabels(request, ctx.job);
  if (args.has("json")) {
    nlohmann::json j = {{"out", o.out.string()},
                        {"project", withProject ? projectFile.string() : std::string()},
                        {"lidar_frames", o.lidarFrames},
                        {"labelled_frames", o.labelledFrames},
                        {"point_frames", o.pointFrames},
                        {"refined_frames", o.refinedFrames},
                        {"synced", o.synced},
                        {"imu_placed", o.placed},
                        {"segmented", o.segmented},
                        {"human_points", o.humanPoints.string()},
                        {"notes", o.notes}};
    ctx.out << jsonText(j, 2) << "\n";
    return kExitOk;
  }
  ctx.out << "labels: " << o.labelledFrames << " of " << o.lidarFrames
          << " LiDAR frames covered by the IMU motion, " << o.pointFrames
          << " with performer points (" << (o.segmented ? "segmented now" : "read") << " "
          << o.humanPoints.string() << ")";
  if (o.refinedFrames) ctx.out << ", " << o.refinedFrames << " at accepted refined poses";
  ctx.out << "\nwrote " << o.out.string() << "\n";
  for (const auto& n : o.notes) ctx.out << "note: " << n << "\n";
  return kExitOk;
}

}  // namespace

void registerMakeLabelsCommand() {
  registerCommand({"make-labels", "write the labels skeleton of a raw capture (fit, export, eval)",
                   kUsage, &runMakeLabels});
}

}  // namespace s4d::cli
