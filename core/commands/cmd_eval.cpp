// `--headless eval SEQ --reference ground_truth|FILE | --estimate glamr:FILE ...`: body and
// trajectory errors of a whole sequence (core/export/motion_eval.h).
#include <cstdio>
#include <ostream>

#include <nlohmann/json.hpp>

#include "core/base/json_text.h"
#include "core/body/procedural_body.h"
#include "core/commands/args.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/export/eval_json.h"
#include "core/export/export_inputs.h"
#include "core/export/motion_eval.h"
#include "core/export/motion_sources.h"

namespace s4d::cli {
namespace {

const char* kUsage =
    "eval SEQ [--reference ground_truth|FILE.npz|FILE.pkl] [--estimate glamr:FILE]\n"
    "         [--align se3|sim3|none] [--rpe-delta N] [--model NPZ] [--project FILE]\n"
    "         [--per-frame] [--json]\n"
    "  Compares a motion of sequence folder SEQ with a reference motion: MPJPE, PA-MPJPE and\n"
    "  G-MPJPE (mm) and ATE and RPE of the pelvis trajectory (m, evo's statistics).\n"
    "  Without --estimate the estimate is the sequence's current motion (accepted fits of the\n"
    "  project, the labels' IMU motion elsewhere) and --reference is required; alignment\n"
    "  defaults to none. With --estimate glamr:FILE (a GLAMR result pickle, the paper's GHPE\n"
    "  benchmark) the reference defaults to ground_truth and alignment to sim3; frames are\n"
    "  paired by index (GLAMR frame i with reference frame i) over the shorter motion.\n"
    "  FILE.npz: poses (N,72), trans (N,3), optional frames (N,) LiDAR frame ids, betas.\n"
    "  FILE.pkl: a labels file's second_person opt_pose/opt_trans.";

void printStats(std::ostream& out, const char* name, const eval::ErrorStatistics& s,
                const char* unit) {
  char line[200];
  std::snprintf(line, sizeof line, "%-9s %10.4f %10.4f %10.4f %10.4f %10.4f %10.4f  %s\n", name,
                s.rmse, s.mean, s.median, s.std, s.min, s.max, unit);
  out << line;
}

int runEval(CommandContext& ctx) {
  ArgParser args;
  args.option("reference").option("estimate").option("align").option("rpe-delta");
  args.option("model").option("project").flag("per-frame").flag("json");
  args.parse(ctx.args, 1, 1);
  const bool glamr = args.has("estimate");
  if (!glamr && !args.has("reference")) throw UsageError("--reference or --estimate is required");
  const std::string alignName = args.get("align", glamr ? "sim3" : "none");
  const auto align = eval::parseTrajectoryAlignment(alignName);
  if (!align ||
      (*align != eval::TrajectoryAlignment::None && *align != eval::TrajectoryAlignment::Se3 &&
       *align != eval::TrajectoryAlignment::Sim3)) {
    throw UsageError("--align expects se3, sim3 or none, got '" + alignName + "'");
  }
  MotionEvalOptions options;
  options.alignment = *align;
  options.rpeDelta = int(args.getInt("rpe-delta", 1));
  if (options.rpeDelta < 1) throw UsageError("--rpe-delta must be >= 1");

  const std::filesystem::path seq = args.positional()[0];
  const SequenceLayout layout = discoverSequence(seq);
  const FramedMotion reference = readReferenceMotion(layout, args.get("reference", "ground_truth"));
  FramedMotion estimate;
  if (glamr) {
    estimate = readEstimateMotion(args.get("estimate"));
  } else {
    ExportInputOptions io;
    io.projectFile = args.get("project");
    const ExportInputs in = loadExportInputs(seq, io);
    estimate = {in.motion.motion, in.labels.frameNum, "current motion of " + layout.name};
  }
  const BodyModel model =
      args.has("model") ? BodyModel::load(args.get("model")) : makeProceduralBodyModel();
  MotionEvalResult r;
  try {
    r = evaluateMotion(model, estimate, reference, options, &ctx.job);
  } catch (const InvalidArgument& e) {
    throw FormatError(estimate.source, e.what());
  }
  if (args.has("json")) {
    nlohmann::json j = motionEvalToJson(r, options.alignment, args.has("per-frame"));
    j["sequence"] = layout.name;
    j["estimate"] = estimate.source;
    j["reference"] = reference.source;
    ctx.out << jsonText(j, 2) << "\n";
    return kExitOk;
  }
  ctx.out << estimate.source << " vs " << reference.source << ": " << r.frameIds.size()
          << " frames paired (" << r.estimateFrames << " estimate, " << r.referenceFrames
          << " reference), alignment " << alignName << ", scale " << r.alignment.scale << "\n"
          << "               rmse       mean     median        std        min        max\n";
  printStats(ctx.out, "MPJPE", r.mpjpe, "mm");
  printStats(ctx.out, "PA-MPJPE", r.paMpjpe, "mm");
  printStats(ctx.out, "G-MPJPE", r.globalMpjpe, "mm");
  printStats(ctx.out, "ATE", r.ate.statistics, "m");
  printStats(ctx.out, "RPE", r.rpe.statistics, "m");
  return kExitOk;
}

}  // namespace

void registerEvalCommand() {
  registerCommand(
      {"eval", "MPJPE/PA-MPJPE/G-MPJPE and ATE/RPE of a sequence's motion", kUsage, &runEval});
}

}  // namespace s4d::cli
