#pragma once
// Sparse voxel grids: integer voxel indices packed into 64-bit keys (21 bits per axis, so
// +-2^20 voxels about the grid origin), an open-addressing hash table of per-voxel cells,
// and a 3D DDA that walks the voxels a segment crosses (Amanatides & Woo).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/base/error.h"
#include "core/base/limits.h"

namespace s4d::mapping {

inline constexpr int kVoxelAxisBits = 21;
inline constexpr std::int64_t kVoxelAxisHalfRange = std::int64_t(1) << (kVoxelAxisBits - 1);
inline constexpr std::uint64_t kNoVoxel = ~std::uint64_t(0);

// Key of voxel (x, y, z), or kNoVoxel when an index is outside the key range.
inline std::uint64_t packVoxel(std::int64_t x, std::int64_t y, std::int64_t z) {
  if (x < -kVoxelAxisHalfRange || x >= kVoxelAxisHalfRange || y < -kVoxelAxisHalfRange ||
      y >= kVoxelAxisHalfRange || z < -kVoxelAxisHalfRange || z >= kVoxelAxisHalfRange)
    return kNoVoxel;
  const auto u = [](std::int64_t v) { return std::uint64_t(v + kVoxelAxisHalfRange); };
  return (u(x) << (2 * kVoxelAxisBits)) | (u(y) << kVoxelAxisBits) | u(z);
}

inline Eigen::Matrix<std::int64_t, 3, 1> unpackVoxel(std::uint64_t key) {
  const std::uint64_t mask = (std::uint64_t(1) << kVoxelAxisBits) - 1;
  return {std::int64_t((key >> (2 * kVoxelAxisBits)) & mask) - kVoxelAxisHalfRange,
          std::int64_t((key >> kVoxelAxisBits) & mask) - kVoxelAxisHalfRange,
          std::int64_t(key & mask) - kVoxelAxisHalfRange};
}

// Open addressing with linear probing; grows at half load. Cells are value-initialized on
// insertion. maxVoxels bounds the memory: inserting beyond it throws Error.
template <class Cell>
class VoxelTable {
 public:
  VoxelTable(std::string name, std::size_t maxVoxels) : name_(std::move(name)), max_(maxVoxels) {}

  std::size_t size() const { return used_; }
  std::size_t capacity() const { return keys_.size(); }
  std::size_t memoryBytes() const { return keys_.size() * (sizeof(std::uint64_t) + sizeof(Cell)); }

  Cell* find(std::uint64_t key) {
    if (keys_.empty()) return nullptr;
    for (std::size_t i = slotOf(key);; i = (i + 1) & mask_) {
      if (keys_[i] == key) return &cells_[i];
      if (keys_[i] == kNoVoxel) return nullptr;
    }
  }
  const Cell* find(std::uint64_t key) const { return const_cast<VoxelTable*>(this)->find(key); }

  Cell& insert(std::uint64_t key) {
    if ((used_ + 1) * 2 > keys_.size()) grow();
    for (std::size_t i = slotOf(key);; i = (i + 1) & mask_) {
      if (keys_[i] == key) return cells_[i];
      if (keys_[i] == kNoVoxel) {
        if (used_ >= max_)
          throw Error(name_ + ": more than " + std::to_string(max_) +
                      " voxels (raise the voxel size or the voxel limit)");
        keys_[i] = key;
        cells_[i] = Cell{};
        ++used_;
        return cells_[i];
      }
    }
  }

  // Calls f(key, cell) for every occupied slot (hash order).
  template <class F>
  void forEach(F&& f) {
    for (std::size_t i = 0; i < keys_.size(); ++i)
      if (keys_[i] != kNoVoxel) f(keys_[i], cells_[i]);
  }
  template <class F>
  void forEach(F&& f) const {
    for (std::size_t i = 0; i < keys_.size(); ++i)
      if (keys_[i] != kNoVoxel) f(keys_[i], cells_[i]);
  }

 private:
  std::size_t slotOf(std::uint64_t key) const {
    std::uint64_t h = key + 0x9e3779b97f4a7c15ull;  // splitmix64 finalizer
    h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
    h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
    return std::size_t(h ^ (h >> 31)) & mask_;
  }
  void grow() {
    const std::size_t next = keys_.empty() ? 1024 : keys_.size() * 2;
    limits::checkAllocation(name_, next, sizeof(std::uint64_t) + sizeof(Cell), "voxel table");
    std::vector<std::uint64_t> oldKeys(next, kNoVoxel);
    std::vector<Cell> oldCells(next);
    oldKeys.swap(keys_);
    oldCells.swap(cells_);
    mask_ = next - 1;
    for (std::size_t i = 0; i < oldKeys.size(); ++i) {
      if (oldKeys[i] == kNoVoxel) continue;
      std::size_t s = slotOf(oldKeys[i]);
      while (keys_[s] != kNoVoxel) s = (s + 1) & mask_;
      keys_[s] = oldKeys[i];
      cells_[s] = oldCells[i];
    }
  }

  std::string name_;
  std::size_t max_;
  std::size_t used_ = 0, mask_ = 0;
  std::vector<std::uint64_t> keys_;
  std::vector<Cell> cells_;
};

// Walks the voxels (edge length 1 / invVoxel) crossed by the segment from -> to, in order,
// calling visit(x, y, z); the start and end voxels are included. visit returns false to stop.
template <class Visit>
void traverseVoxels(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double invVoxel,
                    Visit&& visit) {
  const Eigen::Vector3d p0 = from * invVoxel, p1 = to * invVoxel, d = p1 - p0;
  std::int64_t idx[3], last[3], step[3];
  double tMax[3], tDelta[3];
  std::int64_t steps = 1;
  for (int a = 0; a < 3; ++a) {
    idx[a] = static_cast<std::int64_t>(std::floor(p0[a]));
    last[a] = static_cast<std::int64_t>(std::floor(p1[a]));
    steps += std::abs(last[a] - idx[a]);
    if (d[a] > 0) {
      step[a] = 1;
      tDelta[a] = 1.0 / d[a];
      tMax[a] = (double(idx[a]) + 1.0 - p0[a]) * tDelta[a];
    } else if (d[a] < 0) {
      step[a] = -1;
      tDelta[a] = -1.0 / d[a];
      tMax[a] = (p0[a] - double(idx[a])) * tDelta[a];
    } else {
      step[a] = 0;
      tDelta[a] = tMax[a] = INFINITY;
    }
  }
  for (std::int64_t n = 0; n < steps; ++n) {
    if (!visit(idx[0], idx[1], idx[2])) return;
    const int a = tMax[0] < tMax[1] ? (tMax[0] < tMax[2] ? 0 : 2) : (tMax[1] < tMax[2] ? 1 : 2);
    if (tMax[a] > 1.0) return;
    idx[a] += step[a];
    tMax[a] += tDelta[a];
  }
}

}  // namespace s4d::mapping
