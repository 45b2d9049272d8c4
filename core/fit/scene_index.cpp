#include "core/fit/scene_index.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/base/error.h"

namespace s4d::fit {

SceneIndex::SceneIndex(std::vector<Eigen::Vector3f> points, double cellSize)
    : points_(std::move(points)), cell_(cellSize) {
  if (!(cell_ > 0)) throw InvalidArgument("SceneIndex: cell size must be > 0");
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (!points_[i].allFinite()) continue;
    const Eigen::Vector3i c = cellOf(points_[i].cast<double>());
    cells_[keyOf(c.x(), c.y(), c.z())].push_back(static_cast<std::uint32_t>(i));
  }
}

SceneIndex::Key SceneIndex::keyOf(int x, int y, int z) const {
  // 21 bits per axis: +-1M cells (150 km at 0.15 m) is plenty for one capture.
  const auto u = [](int v) { return static_cast<Key>(v + (1 << 20)) & ((Key(1) << 21) - 1); };
  return (u(x) << 42) | (u(y) << 21) | u(z);
}

Eigen::Vector3i SceneIndex::cellOf(const Eigen::Vector3d& p) const {
  return Eigen::Vector3i(static_cast<int>(std::floor(p.x() / cell_)),
                         static_cast<int>(std::floor(p.y() / cell_)),
                         static_cast<int>(std::floor(p.z() / cell_)));
}

template <typename Visit>
void SceneIndex::forEachNear(const Eigen::Vector3d& p, double radius, Visit&& visit) const {
  if (!p.allFinite()) return;
  const Eigen::Vector3i lo = cellOf(p - Eigen::Vector3d::Constant(radius));
  const Eigen::Vector3i hi = cellOf(p + Eigen::Vector3d::Constant(radius));
  for (int x = lo.x(); x <= hi.x(); ++x)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int z = lo.z(); z <= hi.z(); ++z) {
        const auto it = cells_.find(keyOf(x, y, z));
        if (it == cells_.end()) continue;
        for (const std::uint32_t i : it->second) visit(i);
      }
}

std::int64_t SceneIndex::nearest(const Eigen::Vector3d& p, double radius) const {
  std::int64_t best = -1;
  double bestD2 = radius * radius;
  forEachNear(p, radius, [&](std::uint32_t i) {
    const double d2 = (points_[i].cast<double>() - p).squaredNorm();
    if (d2 <= bestD2) {
      bestD2 = d2;
      best = i;
    }
  });
  return best;
}

std::optional<ScenePlane> SceneIndex::planeNear(const Eigen::Vector3d& p, double radius,
                                                std::size_t maxNeighbours, double levelBand,
                                                bool throughMean) const {
  const std::int64_t n = nearest(p, radius);
  if (n < 0) return std::nullopt;
  const Eigen::Vector3d q = points_[n].cast<double>();
  // Neighbours of the nearest point, closest first (a fixed small count keeps it local).
  const double r = std::min(radius, 0.15);
  std::vector<std::pair<double, std::uint32_t>> near;
  forEachNear(q, r, [&](std::uint32_t i) {
    const Eigen::Vector3d e = points_[i].cast<double>() - q;
    if (e.squaredNorm() <= r * r && std::abs(e.z()) <= levelBand)
      near.emplace_back(e.squaredNorm(), i);
  });
  if (near.size() < 3) return std::nullopt;
  if (near.size() > maxNeighbours) {
    std::nth_element(near.begin(), near.begin() + static_cast<long>(maxNeighbours), near.end());
    near.resize(maxNeighbours);
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& [d, i] : near) mean += points_[i].cast<double>();
  mean /= static_cast<double>(near.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& [d, i] : near) {
    const Eigen::Vector3d e = points_[i].cast<double>() - mean;
    cov += e * e.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d normal = eig.eigenvectors().col(0);
  if (normal.z() < 0) normal = -normal;
  ScenePlane plane;
  plane.point = throughMean ? mean : q;
  plane.normal = normal.normalized();
  return plane;
}

std::optional<ScenePlane> SceneIndex::localPlane(const Eigen::Vector3d& p, double radius) const {
  // Through the nearest point: the mean of all neighbours may sit between two levels (a
  // kerb, a step).
  return planeNear(p, radius, 16, std::numeric_limits<double>::infinity(), false);
}

std::optional<ScenePlane> SceneIndex::levelPlane(const Eigen::Vector3d& p, double radius,
                                                 double levelBand) const {
  return planeNear(p, radius, 32, levelBand, true);
}

}  // namespace s4d::fit
