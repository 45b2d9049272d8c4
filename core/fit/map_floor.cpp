#include "core/fit/map_floor.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "core/base/error.h"

namespace s4d::fit {

MapFloor::MapFloor(const std::vector<Eigen::Vector3f>& points, const MapFloorOptions& options)
    : o_(options), cell_(std::max(0.05, options.radius)) {
  if (!(o_.radius > 0) || !(o_.normalRadius > 0) || !(o_.levelBand > 0) || !(o_.maxAbove >= 0) ||
      !(o_.maxBelow >= 0))
    throw InvalidArgument("map floor: radii and level band must be > 0, bounds >= 0");
  std::unordered_map<Key, std::vector<Eigen::Vector3f>> all;
  for (const Eigen::Vector3f& p : points)
    if (p.allFinite()) all[keyOf(p.head<2>().cast<double>())].push_back(p);
  // Level test per point: PCA of its neighbours within normalRadius.
  const double r2 = o_.normalRadius * o_.normalRadius;
  for (const auto& [key, column] : all)
    for (const Eigen::Vector3f& p : column) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
      int count = 0;
      forEachInColumn(all, p.head<2>().cast<double>(), o_.normalRadius,
                      [&](const Eigen::Vector3f& q) {
                        const Eigen::Vector3d d = (q - p).cast<double>();
                        if (d.squaredNorm() > r2) return;
                        mean += d;
                        outer += d * d.transpose();
                        ++count;
                      });
      if (count < 3) continue;
      mean /= count;
      const Eigen::Matrix3d cov = outer / count - mean * mean.transpose();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
      if (std::abs(eig.eigenvectors().col(0).z()) < o_.minNormalZ) continue;
      floor_[key].push_back(p);
      ++floorCount_;
    }
}

MapFloor::Key MapFloor::keyOf(const Eigen::Vector2d& p) const {
  const auto x = static_cast<std::int64_t>(std::floor(p.x() / cell_));
  const auto y = static_cast<std::int64_t>(std::floor(p.y() / cell_));
  return (x << 32) ^ (y & 0xffffffff);
}

template <typename Visit>
void MapFloor::forEachInColumn(const std::unordered_map<Key, std::vector<Eigen::Vector3f>>& grid,
                               const Eigen::Vector2d& c, double radius, Visit&& visit) const {
  const int span = static_cast<int>(std::ceil(radius / cell_));
  const auto cx = static_cast<std::int64_t>(std::floor(c.x() / cell_));
  const auto cy = static_cast<std::int64_t>(std::floor(c.y() / cell_));
  for (std::int64_t x = cx - span; x <= cx + span; ++x)
    for (std::int64_t y = cy - span; y <= cy + span; ++y) {
      const auto it = grid.find((x << 32) ^ (y & 0xffffffff));
      if (it == grid.end()) continue;
      for (const Eigen::Vector3f& q : it->second) visit(q);
    }
}

std::optional<double> MapFloor::at(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) return std::nullopt;
  const double r2 = o_.radius * o_.radius;
  std::vector<std::pair<double, double>> near;  // (horizontal distance², z)
  forEachInColumn(floor_, p.head<2>(), o_.radius, [&](const Eigen::Vector3f& q) {
    const double dx = q.x() - p.x(), dy = q.y() - p.y(), dz = q.z() - p.z();
    const double d2 = dx * dx + dy * dy;
    if (d2 > r2 || dz > o_.maxAbove || dz < -o_.maxBelow) return;
    near.emplace_back(d2, q.z());
  });
  if (near.empty()) return std::nullopt;
  // The level of the horizontally nearest floor point; its median against sensor noise.
  const double level = std::min_element(near.begin(), near.end())->second;
  std::vector<double> z;
  for (const auto& [d2, h] : near)
    if (std::abs(h - level) <= o_.levelBand) z.push_back(h);
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  return z[z.size() / 2];
}

}  // namespace s4d::fit
