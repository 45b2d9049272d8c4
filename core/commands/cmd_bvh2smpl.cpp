// `--headless bvh2smpl FILE.bvh --out FILE.npz [--model NPZ] [--unit-scale X|auto]
// [--keep-y-up] [--force] [--json]`: BVH skeleton motion (Noitom, CMU, MocapBank, the
// generator's) to SMPL poses and root translation, in the mocap_data/<seq>_second.npz layout.
#include <filesystem>
#include <optional>
#include <ostream>

#include <nlohmann/json.hpp>

#include "core/base/json_text.h"
#include "core/body/body_model.h"
#include "core/commands/args.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/formats/bvh.h"
#include "core/mocap/bvh_to_smpl.h"
#include "core/pipeline/capture_steps.h"

namespace s4d::cli {
namespace {

namespace fs = std::filesystem;

const char* kUsage =
    "bvh2smpl FILE.bvh --out FILE.npz [--model NPZ] [--unit-scale X|auto] [--keep-y-up]\n"
    "                  [--force] [--json]\n"
    "  Converts the BVH motion to SMPL pose parameters (N,72 axis-angle) and root translation\n"
    "  (N,3, metres, SMPL convention pelvis = J0 + trans), betas (10,) zeros and\n"
    "  mocap_framerate (the BVH's), as mocap_data/<seq>_second.npz. Joint names pick the\n"
    "  table (Noitom, CMU, MocapBank). --model: SMPL-layout npz whose rest joints are used\n"
    "  (default: the built-in template). --unit-scale: metres per BVH unit (default 0.01,\n"
    "  centimetres; auto = from the leg length). The Y-up mocap world is turned Z-up unless\n"
    "  --keep-y-up. An existing --out is kept unless --force.";

int runBvh2Smpl(CommandContext& ctx) {
  ArgParser args;
  args.option("out").option("model").option("unit-scale");
  args.flag("json").flag("force").flag("keep-y-up");
  args.parse(ctx.args, 1, 1);
  const fs::path bvhPath = args.positional()[0];
  const fs::path out = args.require("out");
  if (fs::exists(out) && !args.has("force")) throw OutputExists(out.string());
  mocap::BvhToSmplOptions options;
  if (args.get("unit-scale") == "auto") {
    options.unitScale = 0;
  } else {
    options.unitScale = args.getDouble("unit-scale", options.unitScale);
    if (!(options.unitScale > 0)) throw UsageError("--unit-scale must be > 0 or auto");
  }
  options.yUpToZUp = !args.has("keep-y-up");
  std::optional<BodyModel> model;
  if (args.has("model")) {
    model.emplace(BodyModel::load(args.get("model")));
    options.model = &*model;
  }

  pipeline::BvhConvertRequest request;
  request.bvh = bvhPath;
  request.out = out;
  request.options = options;
  request.overwrite = true;  // refused above unless --force
  const pipeline::BvhConvertOutcome converted = pipeline::convertBvhToFile(request, ctx.job);
  const mocap::BvhToSmplResult& r = converted.result;

  int mapped = 0;
  for (const int b : r.map.bvhJoint) mapped += b >= 0;
  if (args.has("json")) {
    nlohmann::json joints = nlohmann::json::object();
    for (int j = 0; j < mocap::kSmplJointCount; ++j)
      joints[mocap::kSmplJointNames[j]] = converted.sourceJoints[j].empty()
                                              ? nlohmann::json(nullptr)
                                              : nlohmann::json(converted.sourceJoints[j]);
    nlohmann::json j = {{"bvh", bvhPath.string()},
                        {"out", out.string()},
                        {"skeleton", r.map.family},
                        {"frames", r.motion.size()},
                        {"mocap_framerate", r.motion.framerate},
                        {"unit_scale", r.unitScale},
                        {"z_up", options.yUpToZUp},
                        {"mapped_joints", mapped},
                        {"joint_map", joints}};
    ctx.out << jsonText(j, 2) << "\n";
    return kExitOk;
  }
  ctx.out << bvhPath.string() << ": " << r.map.family << " skeleton, " << mapped
          << " of 24 SMPL joints driven, " << r.motion.size() << " frames at " << r.motion.framerate
          << " fps, " << r.unitScale << " m per unit\n"
          << "wrote " << out.string() << "\n";
  return kExitOk;
}

}  // namespace

void registerBvh2SmplCommand() {
  registerCommand({"bvh2smpl", "convert a BVH skeleton motion to SMPL poses and translation (npz)",
                   kUsage, &runBvh2Smpl});
}

}  // namespace s4d::cli
