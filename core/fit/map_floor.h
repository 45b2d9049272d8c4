#pragma once
// The floor under a point from the scene map's points (floor_height.h). The map is sparse
// (about 13 cm apart), so a plane fitted around a foot tilts across a step's edge. Instead:
// map points whose neighbourhood is level (PCA normal near vertical) are floor points; the
// floor under a query is the height level of the floor point nearest to it horizontally,
// within a column and a height window (the riser beside a standing foot and the tread above
// it are not its floor). Within half the point spacing of a step's edge the level may be the
// other tread's; a map sampled on closed solids (the generator's) also holds their
// undersides, which this cannot tell from a floor: use mesh_floor.h there.

#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "core/fit/floor_height.h"

namespace s4d::fit {

struct MapFloorOptions {
  double radius = 0.15;        // metres: horizontal radius of the column searched
  double normalRadius = 0.15;  // metres: neighbourhood of the level test
  double minNormalZ = 0.9;     // floor points' PCA normal has |z| above this (25 degrees)
  double maxAbove = 0.30;      // metres: floor higher than this above the query is ignored
  double maxBelow = 0.50;      // metres: floor lower than this below the query is ignored
  double levelBand = 0.03;     // metres: points this close in height form one level
};

class MapFloor : public FloorHeight {
 public:
  explicit MapFloor(const std::vector<Eigen::Vector3f>& points,
                    const MapFloorOptions& options = {});
  // Height (z) of the floor under p, or nullopt when the column holds no floor point.
  std::optional<double> at(const Eigen::Vector3d& p) const override;
  std::size_t floorPoints() const { return floorCount_; }

 private:
  using Key = std::int64_t;
  Key keyOf(const Eigen::Vector2d& p) const;
  template <typename Visit>
  void forEachInColumn(const std::unordered_map<Key, std::vector<Eigen::Vector3f>>& grid,
                       const Eigen::Vector2d& centre, double radius, Visit&& visit) const;

  MapFloorOptions o_;
  double cell_;
  std::unordered_map<Key, std::vector<Eigen::Vector3f>> floor_;  // floor points per column
  std::size_t floorCount_ = 0;
};

}  // namespace s4d::fit
