// `--headless register SOURCE TARGET [--method gicp|ndt|icp] [--voxel M] [--max-iterations N]
// [--max-distance M] [--json]`: the rigid transform mapping SOURCE's points into TARGET's frame.
#include <filesystem>
#include <iomanip>
#include <ostream>

#include <nlohmann/json.hpp>

#include "core/base/json_text.h"
#include "core/commands/args.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/mapping/registration.h"

namespace s4d::cli {
namespace {

namespace fs = std::filesystem;

const char* kUsage =
    "register SOURCE TARGET [--method gicp|ndt|icp] [--voxel M] [--max-iterations N]\n"
    "                       [--max-distance M] [--json]\n"
    "  Registers two point clouds (.pcd or .ply) and prints the 4x4 transform that maps\n"
    "  SOURCE points into TARGET's frame, the fitness (fraction of downsampled source points\n"
    "  with a target point within 0.5 m after alignment) and the RMSE of those inliers.\n"
    "  --method: gicp (default), ndt, icp; --voxel: downsampling of both (default 0.25 m,\n"
    "  0 = none); --max-iterations (default 64); --max-distance: correspondence distance\n"
    "  (default 1 m).";

int runRegister(CommandContext& ctx) {
  ArgParser args;
  args.option("method").option("voxel").option("max-iterations").option("max-distance");
  args.flag("json");
  args.parse(ctx.args, 2, 2);
  mapping::RegistrationOptions options;
  try {
    if (args.has("method")) options.method = mapping::parseRegistrationMethod(args.get("method"));
    options.voxelSize = args.getDouble("voxel", options.voxelSize);
    options.maxIterations = static_cast<int>(args.getInt("max-iterations", options.maxIterations));
    options.maxCorrespondenceDistance =
        args.getDouble("max-distance", options.maxCorrespondenceDistance);
    options.check();
  } catch (const UsageError&) {
    throw;
  } catch (const InvalidArgument& e) {
    throw UsageError(e.what());
  }
  const fs::path sourcePath = args.positional()[0], targetPath = args.positional()[1];
  const PointCloud source = mapping::readCloudFile(sourcePath);
  const PointCloud target = mapping::readCloudFile(targetPath);
  for (const auto* c : {&source, &target})
    if (c->size() < 10)
      throw FormatError((c == &source ? sourcePath : targetPath).string(),
                        "has " + std::to_string(c->size()) + " points; registration needs >= 10");
  ctx.job.reportProgress(0.1, "registering");
  const mapping::RegistrationResult r = mapping::registerClouds(source, target, options);
  ctx.job.reportProgress(1.0, "registered");
  if (args.has("json")) {
    nlohmann::json m = nlohmann::json::array();
    for (int i = 0; i < 4; ++i)
      m.push_back({r.transform(i, 0), r.transform(i, 1), r.transform(i, 2), r.transform(i, 3)});
    nlohmann::json j = {{"source", sourcePath.string()},
                        {"target", targetPath.string()},
                        {"method", mapping::registrationMethodName(options.method)},
                        {"voxel", options.voxelSize},
                        {"transform", m},
                        {"converged", r.converged},
                        {"fitness", r.fitness},
                        {"inlier_rmse", r.inlierRmse},
                        {"source_points", r.sourcePoints},
                        {"target_points", r.targetPoints},
                        {"seconds", r.seconds}};
    ctx.out << jsonText(j, 2) << "\n";
    return kExitOk;
  }
  ctx.out << std::setprecision(9);
  for (int i = 0; i < 4; ++i)
    ctx.out << r.transform(i, 0) << " " << r.transform(i, 1) << " " << r.transform(i, 2) << " "
            << r.transform(i, 3) << "\n";
  ctx.out << std::setprecision(6) << "fitness " << r.fitness << " inlier_rmse " << r.inlierRmse
          << (r.converged ? "" : " (not converged)") << "\n";
  return kExitOk;
}

}  // namespace

void registerRegisterCommand() {
  registerCommand(
      {"register", "register two point clouds (GICP, NDT or ICP)", kUsage, &runRegister});
}

}  // namespace s4d::cli
