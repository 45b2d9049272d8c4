#pragma once
// The floor under a point, for the foot metrics: the height (z) of the walkable surface a
// foot at p stands on, or is sunk into, and how deep p is inside the scene's solid. Two
// sources: the scene map's points (map_floor.h, any capture) and a scene mesh (mesh_floor.h:
// exact on generated sequences, or the mesh the mapping module builds).

#include <algorithm>
#include <optional>

#include <Eigen/Core>

namespace s4d::fit {

class FloorHeight {
 public:
  virtual ~FloorHeight() = default;
  // z of the floor under p (p above it: a foot standing there; p below it: sunk in), or
  // nullopt when no floor is known there.
  virtual std::optional<double> at(const Eigen::Vector3d& p) const = 0;
  // Metres p lies inside the scene's solid (0 outside), or nullopt when no floor is known
  // there. This default measures straight down from the floor at(p); a source that knows
  // the solid (mesh_floor.h) measures to the nearest surface instead, so a foot just past a
  // step's edge is not read as sunk below the step's top.
  virtual std::optional<double> depth(const Eigen::Vector3d& p) const {
    const auto z = at(p);
    if (!z) return std::nullopt;
    return std::max(0.0, *z - p.z());
  }
};

}  // namespace s4d::fit
