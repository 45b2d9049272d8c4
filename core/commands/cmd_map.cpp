// `--headless map SEQ [--voxel M] [--mesh] [--mesh-voxel M] [--out FILE] [--mesh-out FILE]
// [--frame-stride N] [--ray-stride N] [--no-carve] [--project FILE] [--force] [--json]`: the static
// scene map (free-space carving removes what moves) as binary PCD, optionally its TSDF mesh as PLY.
#include <filesystem>
#include <ostream>

#include <nlohmann/json.hpp>

#include "core/base/json_text.h"
#include "core/commands/args.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/mapping/scene_map.h"
#include "core/mapping/scene_mesh.h"
#include "core/pipeline/capture_steps.h"
#include "core/project/project_store.h"

namespace s4d::cli {
namespace {

namespace fs = std::filesystem;

const char* kUsage =
    "map SEQ [--voxel M] [--mesh] [--mesh-voxel M] [--out FILE] [--mesh-out FILE]\n"
    "        [--frame-stride N] [--ray-stride N] [--no-carve] [--project FILE] [--force]\n"
    "        [--json]\n"
    "  Streams SEQ/lidar_data/lidar_frames_rot (or the timed PCDs in lidar_data/) with\n"
    "  lidar_trajectory.txt (one pose per frame) into a sparse voxel map (--voxel, default\n"
    "  0.05 m). Rays from the sensor to every --ray-stride-th return (default 2) carve the\n"
    "  voxels they pass: a voxel is kept when it was hit in >= 2 frames and passed through in\n"
    "  at most half as many frames, so the performer and passers-by vanish (--no-carve: plain\n"
    "  voxel filter). Writes binary PCD\n"
    "  (default SEQ/lidar_data/<seq>_map.pcd). --mesh also fuses the static returns into a\n"
    "  TSDF (--mesh-voxel, default 0.05 m) and writes its marching-tetrahedra surface as\n"
    "  binary PLY (default SEQ/lidar_data/<seq>_mesh.ply). Existing outputs are kept unless\n"
    "  --force. --project FILE: frames whose refined pose the project accepted (trajcheck\n"
    "  --accept) are placed at that pose. Progress on stderr.";

int runMap(CommandContext& ctx) {
  ArgParser args;
  args.option("voxel").option("mesh-voxel").option("out").option("mesh-out");
  args.option("frame-stride").option("ray-stride").option("project");
  args.flag("mesh").flag("no-carve").flag("force").flag("json");
  args.parse(ctx.args, 1, 1);
  const fs::path seq = args.positional()[0];
  mapping::SceneMapOptions options;
  options.voxelSize = args.getDouble("voxel", options.voxelSize);
  options.frameStride = static_cast<int>(args.getInt("frame-stride", options.frameStride));
  options.rayStride = static_cast<int>(args.getInt("ray-stride", options.rayStride));
  options.carve = !args.has("no-carve");
  mapping::SceneMeshOptions meshOptions;
  meshOptions.tsdf.voxelSize = args.getDouble("mesh-voxel", meshOptions.tsdf.voxelSize);
  meshOptions.frameStride = options.frameStride;
  try {
    options.check();
    meshOptions.check();
  } catch (const InvalidArgument& e) {
    throw UsageError(e.what());
  }
  const bool withMesh = args.has("mesh");
  const fs::path out = args.has("out") ? fs::path(args.get("out")) : pipeline::defaultMapPath(seq);
  const fs::path meshOut =
      args.has("mesh-out") ? fs::path(args.get("mesh-out")) : pipeline::defaultMeshPath(seq);
  // Existing outputs without --force: OutputExists from the pipeline, a usage error.

  pipeline::MapBuildRequest request;
  request.sequence = seq;
  request.map = options;
  request.mesh = withMesh;
  request.meshOptions = meshOptions;
  request.out = out;
  request.meshOut = meshOut;
  request.overwrite = args.has("force");
  if (args.has("project")) {
    const fs::path projectFile = args.get("project");
    if (!fs::is_regular_file(projectFile))
      throw FormatError(projectFile.string(), "no such project file");
    ProjectOpenOptions open;
    open.createIfMissing = false;
    ProjectStore store(projectFile, open);
    request.refined = mapping::readRefinedPoses(store);
  }
  const pipeline::MapBuildOutcome map = pipeline::buildSceneMapFiles(request, ctx.job);
  const double seconds = map.seconds;
  const auto& s = map.stats;
  const auto& meshStats = map.meshStats;
  if (args.has("json")) {
    nlohmann::json j = {{"sequence", seq.string()},
                        {"out", out.string()},
                        {"frames", map.frames},
                        {"frames_used", s.framesUsed},
                        {"refined_frames", map.refinedFrames},
                        {"returns", s.returns},
                        {"rays", s.raysCast},
                        {"points", map.points},
                        {"voxels", s.voxels},
                        {"carved_voxels", s.carvedVoxels},
                        {"sparse_voxels", s.sparseVoxels},
                        {"voxel", options.voxelSize},
                        {"bytes_per_voxel", s.bytesPerVoxel},
                        {"map_memory_bytes", s.memoryBytes},
                        {"seconds", seconds}};
    if (withMesh)
      j["mesh"] = {{"out", meshOut.string()},
                   {"voxel", meshOptions.tsdf.voxelSize},
                   {"vertices", meshStats.vertices},
                   {"faces", meshStats.faces},
                   {"volume_voxels", meshStats.volumeVoxels},
                   {"seconds", meshStats.seconds}};
    ctx.out << jsonText(j, 2) << "\n";
    return kExitOk;
  }
  ctx.out << "scene map: " << map.points << " points from " << s.framesUsed << " frames ("
          << s.voxels << " voxels, " << s.carvedVoxels << " carved as free space, "
          << s.sparseVoxels << " too sparse)\nwrote " << out.string() << "\n";
  if (map.refinedFrames)
    ctx.out << map.refinedFrames << " frames placed at their accepted refined pose\n";
  if (withMesh)
    ctx.out << "mesh: " << meshStats.vertices << " vertices, " << meshStats.faces
            << " faces\nwrote " << meshOut.string() << "\n";
  ctx.out << "took " << seconds << " s\n";
  return kExitOk;
}

}  // namespace

void registerMapCommand() {
  registerCommand(
      {"map", "build the static scene map (free-space carving) and its mesh", kUsage, &runMap});
}

}  // namespace s4d::cli
