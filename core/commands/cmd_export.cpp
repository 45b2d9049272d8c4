// `--headless export SEQ --out DIR [--what ...] [--force]`: labels, tracks, trajectories, overlay
// video and report of a sequence (core/export/export_sequence.h).
#include <ostream>

#include <nlohmann/json.hpp>

#include "core/base/json_text.h"
#include "core/commands/args.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/export/export_sequence.h"

namespace s4d::cli {
namespace {

const char* kUsage =
    "export SEQ --out DIR [--what labels,tracks,trajectories,video,report] [--force]\n"
    "           [--model NPZ] [--project FILE] [--reference auto|none|ground_truth|FILE]\n"
    "           [--align se3|sim3|none] [--video-frames N] [--point-stride N] [--json]\n"
    "  Writes <seq>_labels.pkl (SLOPER4D layout, opt_pose/opt_trans = current motion),\n"
    "  <seq>_tracks.txt (MOTChallenge), <seq>_sensor.tum / _performer.tum / _scanner_body.tum,\n"
    "  <seq>_overlay.mp4 and <seq>_report.json + .html into DIR (default: all parts). DIR must\n"
    "  be empty or new unless --force. Files appear complete or not at all (temp + rename).\n"
    "  --video-frames limits the overlay video to the first N frames.";

int runExport(CommandContext& ctx) {
  ArgParser args;
  args.option("out").option("what").flag("force").option("model").option("project");
  args.option("reference").option("align").option("video-frames").option("point-stride");
  args.flag("json");
  args.parse(ctx.args, 1, 1);
  const std::filesystem::path out = args.require("out");
  ExportParts parts;
  try {
    parts = ExportParts::parse(args.get("what", "all"));
  } catch (const InvalidArgument& e) {
    throw UsageError(e.what());
  }
  ExportOptions o;
  o.force = args.has("force");
  o.modelNpz = args.get("model");
  o.projectFile = args.get("project");
  o.reference = args.get("reference", "auto");
  const std::string alignName = args.get("align", "none");
  const auto align = eval::parseTrajectoryAlignment(alignName);
  if (!align) throw UsageError("--align expects se3, sim3 or none, got '" + alignName + "'");
  o.alignment = *align;
  o.video.maxFrames = int(args.getInt("video-frames", -1));
  o.video.pointStride = int(args.getInt("point-stride", 1));
  if (o.video.pointStride < 1) throw UsageError("--point-stride must be >= 1");
  const ExportResult r = exportSequence(args.positional()[0], out, parts, o, ctx.job);
  if (args.has("json")) {
    nlohmann::json j = {
        {"out", out.string()}, {"files", nlohmann::json::array()}, {"notes", r.notes}};
    for (const auto& f : r.files) j["files"].push_back(f.filename().string());
    ctx.out << jsonText(j, 2) << "\n";
    return kExitOk;
  }
  for (const auto& f : r.files) ctx.out << "wrote " << f.string() << "\n";
  for (const auto& n : r.notes) ctx.out << "note: " << n << "\n";
  return kExitOk;
}

}  // namespace

void registerExportCommand() {
  registerCommand({"export", "export labels, tracks, trajectories, overlay video and report",
                   kUsage, &runExport});
}

}  // namespace s4d::cli
