#pragma once
// Test oracle: distance from a point to the generator's true scene surfaces
// (ground_truth/scene_mesh.ply), through a uniform grid of triangle buckets.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "core/pointcloud/ply.h"

namespace s4d::mapping::test {

// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5).
inline double pointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

class SceneSurface {
 public:
  // Distances are exact up to `reach` metres; farther points report >= reach.
  explicit SceneSurface(const std::filesystem::path& meshPly, double reach = 0.5)
      : mesh_(readPlyMesh(meshPly)), cell_(1.0), reach_(reach) {
    for (std::uint32_t f = 0; f < mesh_.faces.size(); ++f) {
      Eigen::Vector3d lo = vertex(f, 0), hi = lo;
      for (int k = 1; k < 3; ++k) {
        lo = lo.cwiseMin(vertex(f, k));
        hi = hi.cwiseMax(vertex(f, k));
      }
      lo.array() -= reach_;
      hi.array() += reach_;
      const auto a = cellOf(lo), b = cellOf(hi);
      for (auto x = a[0]; x <= b[0]; ++x)
        for (auto y = a[1]; y <= b[1]; ++y)
          for (auto z = a[2]; z <= b[2]; ++z) buckets_[key(x, y, z)].push_back(f);
    }
  }

  double distance(const Eigen::Vector3d& p) const {
    const auto c = cellOf(p);
    const auto it = buckets_.find(key(c[0], c[1], c[2]));
    double best = reach_;
    if (it == buckets_.end()) return best;
    for (std::uint32_t f : it->second)
      best = std::min(best, pointTriangleDistance(p, vertex(f, 0), vertex(f, 1), vertex(f, 2)));
    return best;
  }

 private:
  Eigen::Vector3d vertex(std::uint32_t f, int k) const {
    return mesh_.vertices[mesh_.faces[f][k]].cast<double>();
  }
  std::array<std::int64_t, 3> cellOf(const Eigen::Vector3d& p) const {
    return {std::int64_t(std::floor(p.x() / cell_)), std::int64_t(std::floor(p.y() / cell_)),
            std::int64_t(std::floor(p.z() / cell_))};
  }
  static std::int64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
    return ((x + 4096) << 26) | ((y + 4096) << 13) | (z + 4096);
  }

  TriangleMesh mesh_;
  double cell_, reach_;
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> buckets_;
};

}  // namespace s4d::mapping::test
