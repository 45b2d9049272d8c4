#include "core/mapping/scene_mesh.h"

#include <chrono>
#include <string>

#include "core/base/error.h"
#include "core/pointcloud/ply.h"

namespace s4d::mapping {

void SceneMeshOptions::check() const {
  tsdf.check();
  if (frameStride < 1) throw InvalidArgument("mesh option frameStride: must be >= 1");
}

TriangleMesh buildSceneMesh(const MapInput& input, const SceneMapBuilder& map,
                            const SceneMeshOptions& options, JobContext& job,
                            SceneMeshStats* stats) {
  options.check();
  const auto start = std::chrono::steady_clock::now();
  TsdfVolume volume(options.tsdf);
  const std::size_t n = input.size();
  std::size_t fused = 0;
  for (std::size_t i = 0; i < n; i += static_cast<std::size_t>(options.frameStride)) {
    job.throwIfCancelled();
    job.reportProgress(0.9 * double(i) / double(n), "mesh: fusing frames");
    const auto cloud = input.worldFrame(i);
    if (!cloud) continue;  // a gap in the capture
    volume.integrate(input.poses[i].translation, *cloud,
                     [&](std::size_t k) { return map.isStatic(cloud->xyz[k]); });
    ++fused;
  }
  SubJobContext meshJob(job, 0.9, 1.0);
  TriangleMesh mesh = volume.extractMesh(meshJob);
  job.reportProgress(1.0, "mesh: done");
  if (stats) {
    stats->framesFused = fused;
    stats->volumeVoxels = volume.voxelCount();
    stats->memoryBytes = volume.memoryBytes();
    stats->vertices = mesh.vertices.size();
    stats->faces = mesh.faces.size();
    stats->seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return mesh;
}

TriangleMesh readMeshPly(const std::filesystem::path& path) {
  return readPlyMesh(path);
}

void writeMeshPly(const std::filesystem::path& path, const TriangleMesh& mesh) {
  writePly(path, mesh, PlyEncoding::BinaryLittleEndian);
}

}  // namespace s4d::mapping
