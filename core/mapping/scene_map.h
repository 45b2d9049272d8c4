#pragma once
// Scene map with moving-object removal by free-space carving.
//
// Pass 1 streams the frames and counts, per voxel, the frames that hit it (and the centroid
// of its returns). Pass 2 streams them again and walks the ray from the sensor towards every
// rayStride-th return through the grid (3D DDA), stopping carveEndMargin short of the
// return: each occupied voxel on the way counts one pass-through per frame. A voxel is kept
// when hits dominate (passFrames <= maxPassRatio * hitFrames) and it was hit in at least
// minHitFrames frames. The performer and anything else that moves is seen in a few frames
// and crossed by the rays of the others, so it is carved. Only occupied voxels are stored
// (free space never is), so memory grows with the scene surface, not the frame count.

#include <cstddef>
#include <cstdint>
#include <memory>

#include <Eigen/Core>

#include "core/base/job.h"
#include "core/mapping/map_input.h"
#include "core/mapping/voxel_table.h"
#include "core/model/point_cloud.h"

namespace s4d::mapping {

struct SceneMapOptions {
  double voxelSize = 0.05;             // metres: edge of a map voxel (one map point per kept voxel)
  bool carve = true;                   // false: plain voxel-filtered accumulation
  int frameStride = 1;                 // use every k-th frame
  int rayStride = 2;                   // every k-th return of a frame casts a carving ray
  double carveEndMargin = 0.2;         // metres short of the return where a ray stops carving
  double minRange = 0.3;               // returns nearer than this to the sensor are ignored
  double maxRange = 120.0;             // and farther than this
  std::uint32_t minHitFrames = 2;      // a kept voxel was hit in at least this many frames
  double maxPassRatio = 0.5;           // kept when passFrames <= maxPassRatio * hitFrames
  std::size_t maxVoxels = 60'000'000;  // memory cap (see SceneMapStats::bytesPerVoxel)
  // Throws InvalidArgument naming the first bad field.
  void check() const;
};

struct SceneMapStats {
  std::size_t framesUsed = 0;
  std::uint64_t returns = 0;     // points accumulated
  std::uint64_t raysCast = 0;    // carving rays
  std::size_t voxels = 0;        // occupied voxels before the keep rule
  std::size_t carvedVoxels = 0;  // removed because pass-throughs dominate
  std::size_t sparseVoxels = 0;  // removed because hit in fewer than minHitFrames frames
  std::size_t mapPoints = 0;     // kept voxels = points of the map
  std::size_t memoryBytes = 0;   // of the voxel table at its largest
  double bytesPerVoxel = 0;
  double seconds = 0;
};

// One voxel of the map (sums relative to the voxel's corner keep float precision far from
// the origin).
struct MapVoxel {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  std::uint32_t points = 0;
  float intensitySum = 0;
  std::uint32_t hitFrames = 0;
  std::uint32_t passFrames = 0;
  std::uint32_t stamp = 0;  // 1 + the last frame counted (so each frame counts once)
  bool kept = false;
};

// The carving map as a reusable object (the mesh asks it which returns are static).
class SceneMapBuilder {
 public:
  explicit SceneMapBuilder(const SceneMapOptions& options);

  // Pass 1: the frame's returns (world coordinates), seen from `sensor`.
  void addHits(const Eigen::Vector3d& sensor, const PointCloud& world, std::uint32_t frame);
  // Pass 2: carving rays of the same frame.
  void addPasses(const Eigen::Vector3d& sensor, const PointCloud& world, std::uint32_t frame);
  // Applies the keep rule; call after both passes.
  void finish();

  // After finish(): whether the voxel of p is kept.
  bool isStatic(const Eigen::Vector3f& p) const;
  // One point per kept voxel (centroid; mean intensity when the frames had intensity).
  PointCloud cloud() const;
  const SceneMapStats& stats() const { return stats_; }
  SceneMapStats& stats() { return stats_; }
  const SceneMapOptions& options() const { return options_; }

 private:
  std::uint64_t keyOf(const Eigen::Vector3d& p) const;
  bool inRange(const Eigen::Vector3d& sensor, const Eigen::Vector3f& p) const;

  SceneMapOptions options_;
  double inv_;
  bool withIntensity_ = true;
  VoxelTable<MapVoxel> table_;
  SceneMapStats stats_;
};

struct SceneMapResult {
  PointCloud cloud;
  SceneMapStats stats;
};

// Both passes over the input with progress in [0, 1] ("mapping: hits", "mapping: carving")
// and cancellation. The builder is kept for callers that go on (the mesh).
SceneMapResult buildSceneMap(const MapInput& input, const SceneMapOptions& options, JobContext& job,
                             std::unique_ptr<SceneMapBuilder>* builderOut = nullptr);

}  // namespace s4d::mapping
