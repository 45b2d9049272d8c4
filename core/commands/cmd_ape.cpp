// `ape REF EST`: absolute pose error as evo_ape computes it (core/eval/ape.h).

#include <ostream>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/base/json_text.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/commands/trajectory_eval_cli.h"
#include "core/eval/ape.h"

namespace s4d::cli {
namespace {

int runApe(CommandContext& ctx) {
  ArgParser args;
  declareTrajectoryEvalOptions(args);
  args.parse(ctx.args, 2, 2);
  eval::ApeOptions o;
  o.relation = poseRelationFrom(args);
  o.alignment = alignmentFrom(args);
  const TrajectoryPair p = readTrajectoryPair(args);
  eval::ApeResult r;
  try {
    r = eval::computeApe(p.reference, p.estimate, o);
  } catch (const InvalidArgument& e) {
    throw FormatError(p.estimatePath, e.what());
  }
  const std::string unit(eval::poseRelationUnit(o.relation));
  if (args.has("json")) {
    nlohmann::json j = statisticsJson(r.statistics);
    j["metric"] = "APE";
    j["pose_relation"] = std::string(eval::poseRelationName(o.relation));
    j["unit"] = unit;
    j["alignment"] = std::string(eval::trajectoryAlignmentName(o.alignment.mode));
    j["scale"] = r.alignment.scale;
    j["alignment_rotation"] = {
        r.alignment.rotation(0, 0), r.alignment.rotation(0, 1), r.alignment.rotation(0, 2),
        r.alignment.rotation(1, 0), r.alignment.rotation(1, 1), r.alignment.rotation(1, 2),
        r.alignment.rotation(2, 0), r.alignment.rotation(2, 1), r.alignment.rotation(2, 2)};
    j["alignment_translation"] = {r.alignment.translation.x(), r.alignment.translation.y(),
                                  r.alignment.translation.z()};
    j["format"] = p.format;
    j["reference_poses"] = p.referencePoses;
    j["estimate_poses"] = p.estimatePoses;
    j["matched_poses"] = p.reference.size();
    ctx.out << jsonText(j, 2) << "\n";
    return kExitOk;
  }
  ctx.out << "Compared " << p.reference.size() << " absolute pose pairs (" << p.referencePoses
          << " reference, " << p.estimatePoses << " estimate poses).\n"
          << alignmentLine(o.alignment.mode, r.alignment) << "\n\n"
          << "APE w.r.t. " << eval::poseRelationTitle(o.relation)
          << (unit.empty() ? std::string() : " (" + unit + ")") << "\n\n";
  printStatistics(ctx.out, r.statistics);
  return kExitOk;
}

}  // namespace

void registerApeCommand() {
  registerCommand(
      {"ape", "absolute pose error of a trajectory against a reference (as evo_ape)",
       "ape REF EST [--format tum|kitti|sloper4d] [--align none|se3|sim3|origin|scale] "
       "[--n-to-align N] [--pose-relation trans_part|angle_deg|angle_rad|rot_part|full] "
       "[--t-max-diff S] [--t-offset S] [--json]",
       &runApe});
}

}  // namespace s4d::cli
