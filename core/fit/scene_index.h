#pragma once
// The scene surfaces near the performer, for the foot-contact term and the contact metrics:
// scene-map points in a uniform voxel hash, queried for the nearest point and the local
// plane (PCA of the neighbours) within a radius.

#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

namespace s4d::fit {

struct ScenePlane {
  Eigen::Vector3d point;   // nearest scene point
  Eigen::Vector3d normal;  // unit, pointing up (normal.z >= 0)
  // Distance of p along the normal (positive above the surface).
  double signedDistance(const Eigen::Vector3d& p) const { return normal.dot(p - point); }
};

class SceneIndex {
 public:
  // cellSize: voxel edge in metres (about the query radius is best).
  explicit SceneIndex(std::vector<Eigen::Vector3f> points, double cellSize = 0.15);

  std::size_t size() const { return points_.size(); }
  const std::vector<Eigen::Vector3f>& points() const { return points_; }
  // Nearest point within `radius`, or -1.
  std::int64_t nearest(const Eigen::Vector3d& p, double radius) const;
  // Plane through the neighbours (at most 16 within `radius`) of the nearest point to p;
  // nullopt when fewer than 3 neighbours are found.
  std::optional<ScenePlane> localPlane(const Eigen::Vector3d& p, double radius) const;
  // The level surface under p with the points' noise averaged out: the neighbours (at most
  // 32 within `radius`, capped at 0.15 m) of the nearest point whose heights are within
  // `levelBand` of its own (a step's other tread is not averaged in), and the plane through
  // their mean. nullopt when fewer than 3 are found.
  std::optional<ScenePlane> levelPlane(const Eigen::Vector3d& p, double radius,
                                       double levelBand) const;

 private:
  using Key = std::int64_t;
  Key keyOf(int x, int y, int z) const;
  Eigen::Vector3i cellOf(const Eigen::Vector3d& p) const;
  std::optional<ScenePlane> planeNear(const Eigen::Vector3d& p, double radius,
                                      std::size_t maxNeighbours, double levelBand,
                                      bool throughMean) const;
  template <typename Visit>
  void forEachNear(const Eigen::Vector3d& p, double radius, Visit&& visit) const;

  std::vector<Eigen::Vector3f> points_;
  double cell_;
  std::unordered_map<Key, std::vector<std::uint32_t>> cells_;
};

}  // namespace s4d::fit
