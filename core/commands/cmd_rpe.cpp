// `rpe REF EST`: relative pose error as evo_rpe computes it (core/eval/rpe.h).

#include <ostream>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/base/json_text.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/commands/trajectory_eval_cli.h"
#include "core/eval/rpe.h"

namespace s4d::cli {
namespace {

int runRpe(CommandContext& ctx) {
  ArgParser args;
  declareTrajectoryEvalOptions(args);
  args.option("delta")
      .option("unit")
      .option("delta-tol")
      .flag("all-pairs")
      .flag("pairs-from-reference");
  args.parse(ctx.args, 2, 2);
  eval::RpeOptions o;
  o.relation = poseRelationFrom(args);
  o.alignment = alignmentFrom(args);
  o.delta = args.getDouble("delta", o.delta);
  const std::string unit = args.get("unit", "frames");
  if (unit == "frames") {
    o.unit = eval::DeltaUnit::Frames;
  } else if (unit == "m") {
    o.unit = eval::DeltaUnit::Meters;
  } else {
    throw UsageError("--unit expects frames or m, got '" + unit + "'");
  }
  o.relativeDeltaTolerance = args.getDouble("delta-tol", o.relativeDeltaTolerance);
  o.allPairs = args.has("all-pairs");
  o.pairsFromReference = args.has("pairs-from-reference");
  if (o.unit == eval::DeltaUnit::Frames && (o.delta < 1 || o.delta != static_cast<long>(o.delta)))
    throw UsageError("--delta must be a positive integer with --unit frames");
  if (!(o.delta > 0)) throw UsageError("--delta must be positive");
  const TrajectoryPair p = readTrajectoryPair(args);
  eval::RpeResult r;
  try {
    r = eval::computeRpe(p.reference, p.estimate, o);
  } catch (const InvalidArgument& e) {
    throw FormatError(p.estimatePath, e.what());
  }
  const std::string errorUnit(eval::poseRelationUnit(o.relation));
  if (args.has("json")) {
    nlohmann::json j = statisticsJson(r.statistics);
    j["metric"] = "RPE";
    j["pose_relation"] = std::string(eval::poseRelationName(o.relation));
    j["unit"] = errorUnit;
    j["delta"] = o.delta;
    j["delta_unit"] = unit;
    j["all_pairs"] = o.allPairs;
    j["pairs"] = r.pairs.size();
    j["alignment"] = std::string(eval::trajectoryAlignmentName(o.alignment.mode));
    j["scale"] = r.alignment.scale;
    j["format"] = p.format;
    j["reference_poses"] = p.referencePoses;
    j["estimate_poses"] = p.estimatePoses;
    j["matched_poses"] = p.reference.size();
    ctx.out << jsonText(j, 2) << "\n";
    return kExitOk;
  }
  ctx.out << "Compared " << r.pairs.size() << " relative pose pairs of " << p.reference.size()
          << " matched poses.\n"
          << alignmentLine(o.alignment.mode, r.alignment) << "\n\n"
          << "RPE w.r.t. " << eval::poseRelationTitle(o.relation)
          << (errorUnit.empty() ? std::string() : " (" + errorUnit + ")")
          << "\nfor delta = " << o.delta << " (" << unit << ") using "
          << (o.allPairs ? "all" : "consecutive") << " pairs\n\n";
  printStatistics(ctx.out, r.statistics);
  return kExitOk;
}

}  // namespace

void registerRpeCommand() {
  registerCommand({"rpe", "relative pose error of a trajectory against a reference (as evo_rpe)",
                   "rpe REF EST [--format tum|kitti|sloper4d] [--delta N] [--unit frames|m] "
                   "[--delta-tol REL] [--all-pairs] [--pairs-from-reference] "
                   "[--align none|se3|sim3|origin|scale] [--n-to-align N] "
                   "[--pose-relation trans_part|angle_deg|angle_rad|rot_part|full] "
                   "[--t-max-diff S] [--t-offset S] [--json]",
                   &runRpe});
}

}  // namespace s4d::cli
