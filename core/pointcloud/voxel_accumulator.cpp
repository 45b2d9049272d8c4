#include "core/pointcloud/voxel_accumulator.h"

#include <cmath>

#include "core/base/error.h"

namespace s4d {
namespace {

constexpr std::int64_t kHalfRange = std::int64_t(1) << 20;

inline std::uint64_t packKey(std::int64_t x, std::int64_t y, std::int64_t z) {
  return (std::uint64_t(x + kHalfRange) << 42) | (std::uint64_t(y + kHalfRange) << 21) |
         std::uint64_t(z + kHalfRange);
}
inline Eigen::Vector3d unpackKey(std::uint64_t key) {
  const std::uint64_t m = (std::uint64_t(1) << 21) - 1;
  return Eigen::Vector3d(double(std::int64_t((key >> 42) & m) - kHalfRange),
                         double(std::int64_t((key >> 21) & m) - kHalfRange),
                         double(std::int64_t(key & m) - kHalfRange));
}
inline bool inRange(std::int64_t v) {
  return v >= -kHalfRange && v < kHalfRange;
}
inline std::size_t slotOf(std::uint64_t key, unsigned bits) {
  return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> (64 - bits));
}

}  // namespace

VoxelAccumulator::VoxelAccumulator(float voxelSize, const Eigen::Vector3d& origin,
                                   bool withIntensity, bool withRgb)
    : size_(voxelSize),
      invSize_(1.0 / voxelSize),
      origin_(origin),
      withIntensity_(withIntensity),
      withRgb_(withRgb) {
  if (!(voxelSize > 0) || !std::isfinite(voxelSize))
    throw InvalidArgument("voxel size must be positive and finite");
  bits_ = 15;
  const std::size_t cap = std::size_t(1) << bits_;
  keys_.assign(cap, kEmpty);
  sums_.assign(cap, Eigen::Vector3f::Zero());
  counts_.assign(cap, 0);
  if (withIntensity_) intensitySums_.assign(cap, 0.f);
  if (withRgb_) rgbSums_.assign(3 * cap, 0);
}

std::size_t VoxelAccumulator::memoryBytes() const {
  return keys_.size() * (8 + 12 + 4) + intensitySums_.size() * 4 + rgbSums_.size() * 4;
}

void VoxelAccumulator::grow() {
  std::vector<std::uint64_t> keys = std::move(keys_);
  std::vector<Eigen::Vector3f> sums = std::move(sums_);
  std::vector<std::uint32_t> counts = std::move(counts_);
  std::vector<float> intensity = std::move(intensitySums_);
  std::vector<std::uint32_t> rgb = std::move(rgbSums_);
  ++bits_;
  const std::size_t cap = std::size_t(1) << bits_;
  keys_.assign(cap, kEmpty);
  sums_.assign(cap, Eigen::Vector3f::Zero());
  counts_.assign(cap, 0);
  if (withIntensity_) intensitySums_.assign(cap, 0.f);
  if (withRgb_) rgbSums_.assign(3 * cap, 0);
  const std::size_t mask = cap - 1;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (keys[i] == kEmpty) continue;
    std::size_t s = slotOf(keys[i], bits_);
    while (keys_[s] != kEmpty) s = (s + 1) & mask;
    keys_[s] = keys[i];
    sums_[s] = sums[i];
    counts_[s] = counts[i];
    if (withIntensity_) intensitySums_[s] = intensity[i];
    if (withRgb_)
      for (int k = 0; k < 3; ++k) rgbSums_[3 * s + k] = rgb[3 * i + k];
  }
}

std::size_t VoxelAccumulator::findOrInsert(std::uint64_t key) {
  std::size_t mask = keys_.size() - 1;
  std::size_t s = slotOf(key, bits_);
  for (;;) {
    const std::uint64_t k = keys_[s];
    if (k == key) return s;
    if (k == kEmpty) break;
    s = (s + 1) & mask;
  }
  if ((used_ + 1) * 4 > keys_.size() * 3) {  // load factor under 3/4: memory over probes
    grow();
    mask = keys_.size() - 1;
    s = slotOf(key, bits_);
    while (keys_[s] != kEmpty) s = (s + 1) & mask;
  }
  keys_[s] = key;
  ++used_;
  return s;
}

template <bool kIntensity, bool kRgb>
void VoxelAccumulator::addChunk(const PointCloud& chunk) {
  const std::size_t n = chunk.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d rel = chunk.xyz[i].cast<double>() - origin_;
    const std::int64_t ix = static_cast<std::int64_t>(std::floor(rel.x() * invSize_));
    const std::int64_t iy = static_cast<std::int64_t>(std::floor(rel.y() * invSize_));
    const std::int64_t iz = static_cast<std::int64_t>(std::floor(rel.z() * invSize_));
    if (!inRange(ix) || !inRange(iy) || !inRange(iz)) {
      ++outOfRange_;
      continue;
    }
    const std::size_t s = findOrInsert(packKey(ix, iy, iz));
    // Offsets inside the voxel keep float sums precise far from the origin.
    sums_[s] +=
        (rel - Eigen::Vector3d(double(ix), double(iy), double(iz)) * double(size_)).cast<float>();
    ++counts_[s];
    if constexpr (kIntensity) intensitySums_[s] += chunk.intensity[i];
    if constexpr (kRgb) {
      const std::uint32_t c = chunk.rgb[i];
      rgbSums_[3 * s] += (c >> 16) & 0xff;
      rgbSums_[3 * s + 1] += (c >> 8) & 0xff;
      rgbSums_[3 * s + 2] += c & 0xff;
    }
  }
  points_ += n;
}

void VoxelAccumulator::add(const PointCloud& chunk) {
  const bool in = withIntensity_ && chunk.hasIntensity();
  const bool rgb = withRgb_ && chunk.hasRgb();
  if (in && rgb)
    addChunk<true, true>(chunk);
  else if (in)
    addChunk<true, false>(chunk);
  else if (rgb)
    addChunk<false, true>(chunk);
  else
    addChunk<false, false>(chunk);
}

void VoxelAccumulator::addFiner(const VoxelAccumulator& f) {
  const Eigen::Vector3d shift = f.origin_ - origin_;
  for (std::size_t i = 0; i < f.keys_.size(); ++i) {
    if (f.keys_[i] == kEmpty) continue;
    const std::uint32_t n = f.counts_[i];
    const Eigen::Vector3d centroid =
        shift + unpackKey(f.keys_[i]) * double(f.size_) + (f.sums_[i] / float(n)).cast<double>();
    const std::int64_t ix = static_cast<std::int64_t>(std::floor(centroid.x() * invSize_));
    const std::int64_t iy = static_cast<std::int64_t>(std::floor(centroid.y() * invSize_));
    const std::int64_t iz = static_cast<std::int64_t>(std::floor(centroid.z() * invSize_));
    if (!inRange(ix) || !inRange(iy) || !inRange(iz)) {
      outOfRange_ += n;
      continue;
    }
    const std::size_t s = findOrInsert(packKey(ix, iy, iz));
    const Eigen::Vector3d corner =
        Eigen::Vector3d(double(ix), double(iy), double(iz)) * double(size_);
    // Fine sums are relative to the fine voxel corner: move them to the coarse corner.
    const Eigen::Vector3d fineCorner = shift + unpackKey(f.keys_[i]) * double(f.size_);
    sums_[s] += (f.sums_[i].cast<double>() + (fineCorner - corner) * double(n)).cast<float>();
    counts_[s] += n;
    if (withIntensity_ && f.withIntensity_) intensitySums_[s] += f.intensitySums_[i];
    if (withRgb_ && f.withRgb_)
      for (int k = 0; k < 3; ++k) rgbSums_[3 * s + k] += f.rgbSums_[3 * i + k];
  }
  points_ += f.points_;
}

PointCloud VoxelAccumulator::centroids(std::size_t maxPoints) const {
  PointCloud out;
  const std::size_t keep = std::min(used_, maxPoints);
  out.xyz.reserve(keep);
  if (withIntensity_) out.intensity.reserve(keep);
  if (withRgb_) out.rgb.reserve(keep);
  // Take occupied slot number j when floor(j * keep / used) advances: exactly `keep` voxels.
  std::size_t occupied = 0;
  for (std::size_t i = 0; i < keys_.size() && out.xyz.size() < keep; ++i) {
    if (keys_[i] == kEmpty) continue;
    const std::size_t j = occupied++;
    if (keep < used_ && (j * keep) / used_ == ((j + 1) * keep) / used_) continue;
    const float n = static_cast<float>(counts_[i]);
    const Eigen::Vector3d corner = unpackKey(keys_[i]) * double(size_);
    out.xyz.push_back((origin_ + corner + (sums_[i] / n).cast<double>()).cast<float>());
    if (withIntensity_) out.intensity.push_back(intensitySums_[i] / n);
    if (withRgb_) {
      auto mean = [&](int k) { return std::uint32_t(std::lround(rgbSums_[3 * i + k] / n)); };
      out.rgb.push_back((mean(0) << 16) | (mean(1) << 8) | mean(2));
    }
  }
  return out;
}

}  // namespace s4d
