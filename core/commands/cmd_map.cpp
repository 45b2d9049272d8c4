// `--headless map SEQ [--voxel M] [--mesh] [--mesh-voxel M] [--out FILE] [--mesh-out FILE]
// [--frame-stride N] [--ray-stride N] [--no-carve] [--force] [--json]`: the static scene map
// (free-space carving removes what moves) as binary PCD, optionally its TSDF mesh as PLY.
#include <chrono>
#include <filesystem>
#include <memory>
#include <ostream>

#include <nlohmann/json.hpp>

#include "core/commands/args.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/mapping/map_input.h"
#include "core/mapping/scene_map.h"
#include "core/mapping/scene_mesh.h"
#include "core/pointcloud/pcd.h"

namespace s4d::cli {
namespace {

namespace fs = std::filesystem;

const char* kUsage =
    "map SEQ [--voxel M] [--mesh] [--mesh-voxel M] [--out FILE] [--mesh-out FILE]\n"
    "        [--frame-stride N] [--ray-stride N] [--no-carve] [--force] [--json]\n"
    "  Streams SEQ/lidar_data/lidar_frames_rot with lidar_trajectory.txt (one pose per frame)\n"
    "  into a sparse voxel map (--voxel, default 0.05 m). Rays from the sensor to every\n"
    "  --ray-stride-th return (default 2) carve the voxels they pass: a voxel is kept when it\n"
    "  was hit in >= 2 frames and passed through in at most half as many frames, so the\n"
    "  performer and passers-by vanish (--no-carve: plain voxel filter). Writes binary PCD\n"
    "  (default SEQ/lidar_data/<seq>_map.pcd). --mesh also fuses the static returns into a\n"
    "  TSDF (--mesh-voxel, default 0.05 m) and writes its marching-tetrahedra surface as\n"
    "  binary PLY (default SEQ/lidar_data/<seq>_mesh.ply). Existing outputs are kept unless\n"
    "  --force. Progress on stderr.";

fs::path defaultOutput(const fs::path& seq, const char* suffix) {
  std::string name = fs::weakly_canonical(seq).filename().string();
  if (name.empty()) name = "scene";
  return seq / "lidar_data" / (name + suffix);
}

int runMap(CommandContext& ctx) {
  ArgParser args;
  args.option("voxel").option("mesh-voxel").option("out").option("mesh-out");
  args.option("frame-stride").option("ray-stride");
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
  const fs::path out = args.has("out") ? fs::path(args.get("out")) : defaultOutput(seq, "_map.pcd");
  const fs::path meshOut =
      args.has("mesh-out") ? fs::path(args.get("mesh-out")) : defaultOutput(seq, "_mesh.ply");
  if (!args.has("force")) {
    if (fs::exists(out)) throw UsageError(out.string() + " exists; pass --force to overwrite it");
    if (withMesh && fs::exists(meshOut))
      throw UsageError(meshOut.string() + " exists; pass --force to overwrite it");
  }

  const auto start = std::chrono::steady_clock::now();
  const mapping::MapInput input = mapping::openSequenceMapInput(seq);
  std::unique_ptr<mapping::SceneMapBuilder> builder;
  SubJobContext mapJob(ctx.job, 0.0, withMesh ? 0.6 : 1.0);
  const mapping::SceneMapResult map = mapping::buildSceneMap(input, options, mapJob, &builder);
  writePcd(out, map.cloud);
  mapping::SceneMeshStats meshStats;
  if (withMesh) {
    SubJobContext meshJob(ctx.job, 0.6, 1.0);
    const TriangleMesh mesh =
        mapping::buildSceneMesh(input, *builder, meshOptions, meshJob, &meshStats);
    mapping::writeMeshPly(meshOut, mesh);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto& s = map.stats;
  if (args.has("json")) {
    nlohmann::json j = {{"sequence", seq.string()},
                        {"out", out.string()},
                        {"frames", input.size()},
                        {"frames_used", s.framesUsed},
                        {"returns", s.returns},
                        {"rays", s.raysCast},
                        {"points", map.cloud.size()},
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
    ctx.out << j.dump(2) << "\n";
    return kExitOk;
  }
  ctx.out << "scene map: " << map.cloud.size() << " points from " << s.framesUsed << " frames ("
          << s.voxels << " voxels, " << s.carvedVoxels << " carved as free space, "
          << s.sparseVoxels << " too sparse)\nwrote " << out.string() << "\n";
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
