#pragma once
// The floor under a point, for the foot metrics: the height (z) of the walkable surface a
// foot at p stands on, or is sunk into. Two sources: the scene map's points (map_floor.h,
// any capture) and a scene mesh (mesh_floor.h: exact on generated sequences, or the mesh
// the mapping module builds).

#include <optional>

#include <Eigen/Core>

namespace s4d::fit {

class FloorHeight {
 public:
  virtual ~FloorHeight() = default;
  // z of the floor under p (p above it: a foot standing there; p below it: sunk in), or
  // nullopt when no floor is known there.
  virtual std::optional<double> at(const Eigen::Vector3d& p) const = 0;
};

}  // namespace s4d::fit
