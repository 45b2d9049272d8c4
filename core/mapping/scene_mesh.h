#pragma once
// The static scene's surface mesh: the frames are streamed once more and only returns whose
// map voxel survived the carving are fused (so the performer leaves no surface), then the
// volume is meshed. Mesh files are binary PLY (vertices + triangle faces).

#include <filesystem>

#include "core/base/job.h"
#include "core/mapping/map_input.h"
#include "core/mapping/scene_map.h"
#include "core/mapping/tsdf_volume.h"
#include "core/pointcloud/triangle_mesh.h"

namespace s4d::mapping {

struct SceneMeshOptions {
  TsdfOptions tsdf;
  int frameStride = 1;  // fuse every k-th frame
  // Throws InvalidArgument naming the first bad field.
  void check() const;
};

struct SceneMeshStats {
  std::size_t framesFused = 0;
  std::size_t volumeVoxels = 0;
  std::size_t memoryBytes = 0;
  std::size_t vertices = 0, faces = 0;
  double seconds = 0;
};

// `map` is the finished builder of buildSceneMap over the same input. Progress in [0, 1].
TriangleMesh buildSceneMesh(const MapInput& input, const SceneMapBuilder& map,
                            const SceneMeshOptions& options, JobContext& job,
                            SceneMeshStats* stats = nullptr);

// The mesh layer of the 3D view reads meshes through these (readPlyMesh / writePly).
TriangleMesh readMeshPly(const std::filesystem::path& path);
void writeMeshPly(const std::filesystem::path& path, const TriangleMesh& mesh);

}  // namespace s4d::mapping
