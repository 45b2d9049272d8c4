#pragma once
// Truncated signed distance fusion of LiDAR returns into a sparse voxel grid, meshed by
// marching tetrahedra (each cube of eight neighbouring samples split into six tetrahedra
// around its main diagonal: no case tables, and neighbouring cubes share their faces' split,
// so the mesh has no cracks). Positive distance is in front of the surface (the sensor side).

#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include "core/base/job.h"
#include "core/mapping/voxel_table.h"
#include "core/model/point_cloud.h"
#include "core/pointcloud/triangle_mesh.h"

namespace s4d::mapping {

struct TsdfOptions {
  double voxelSize = 0.05;  // metres between distance samples (the mesh resolution)
  double truncation = 0;    // metres; 0 = 3 voxels
  int rayStride = 1;        // every k-th return is fused
  float minWeight = 2.0f;   // samples fused fewer times are unknown (no surface there)
  std::size_t maxVoxels = 60'000'000;
  // Throws InvalidArgument naming the first bad field.
  void check() const;
  double truncationDistance() const { return truncation > 0 ? truncation : 3 * voxelSize; }
};

struct TsdfSample {
  float distance = 0;  // truncated distance / truncation, in [-1, 1]
  float weight = 0;
};

class TsdfVolume {
 public:
  explicit TsdfVolume(const TsdfOptions& options);

  // Fuses the returns (world) seen from `sensor`; keep(i) says whether return i is used.
  template <class Keep>
  void integrate(const Eigen::Vector3d& sensor, const PointCloud& world, Keep&& keep) {
    for (std::size_t i = 0; i < world.size(); i += rayStride_)
      if (keep(i)) integrateRay(sensor, world.xyz[i].cast<double>());
  }
  void integrate(const Eigen::Vector3d& sensor, const PointCloud& world) {
    integrate(sensor, world, [](std::size_t) { return true; });
  }

  // The zero crossing as triangles, oriented with their normals towards positive distance.
  TriangleMesh extractMesh(JobContext& job) const;

  std::size_t voxelCount() const { return table_.size(); }
  std::size_t memoryBytes() const { return table_.memoryBytes(); }
  // The sample at voxel (x, y, z), or null.
  const TsdfSample* sample(std::int64_t x, std::int64_t y, std::int64_t z) const {
    const std::uint64_t key = packVoxel(x, y, z);
    return key == kNoVoxel ? nullptr : table_.find(key);
  }

 private:
  void integrateRay(const Eigen::Vector3d& sensor, const Eigen::Vector3d& point);

  TsdfOptions options_;
  double inv_, trunc_;
  std::size_t rayStride_;
  VoxelTable<TsdfSample> table_;
};

}  // namespace s4d::mapping
