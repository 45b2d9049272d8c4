#pragma once
// Voxel-grid downsampling that accumulates point chunks: one open-addressing hash slot per
// occupied voxel holding the sums of its points (centroid, mean intensity, mean colour).
// Memory grows with occupied voxels, not with points, so a map streams through it.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/model/point_cloud.h"

namespace s4d {

class VoxelAccumulator {
 public:
  // Voxel keys are relative to `origin` (metres) with 21 bits per axis: +-2^20 voxels.
  VoxelAccumulator(float voxelSize, const Eigen::Vector3d& origin, bool withIntensity,
                   bool withRgb);

  // Adds every point of the chunk (its intensity/rgb when both sides have them).
  void add(const PointCloud& chunk);
  // Adds the content of every voxel of a finer accumulator, weighted by its point count,
  // so coarse centroids are the means of all original points (not of fine centroids).
  void addFiner(const VoxelAccumulator& finer);

  float voxelSize() const { return size_; }
  std::size_t voxelCount() const { return used_; }
  std::uint64_t pointCount() const { return points_; }
  std::uint64_t outOfRange() const { return outOfRange_; }  // points beyond the key range
  std::size_t memoryBytes() const;

  // One point per voxel. When there are more than maxPoints voxels, an even subsample of
  // them (every k-th occupied slot; slots are in hash order, so spatially uniform).
  PointCloud centroids(std::size_t maxPoints = static_cast<std::size_t>(-1)) const;

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t(0);
  std::size_t findOrInsert(std::uint64_t key);
  void grow();
  template <bool kIntensity, bool kRgb>
  void addChunk(const PointCloud& chunk);

  float size_;
  double invSize_;
  Eigen::Vector3d origin_;
  bool withIntensity_, withRgb_;
  std::size_t used_ = 0;
  std::uint64_t points_ = 0, outOfRange_ = 0;
  unsigned bits_ = 0;
  std::vector<std::uint64_t> keys_;
  std::vector<Eigen::Vector3f> sums_;  // of (point - voxel corner)
  std::vector<std::uint32_t> counts_;
  std::vector<float> intensitySums_;
  std::vector<std::uint32_t> rgbSums_;  // 3 per slot
};

}  // namespace s4d
