#pragma once
// The floor under a point from a scene mesh made of closed shells whose faces wind outward
// (floor_height.h), such as the generator's scene_mesh.ply (boxes that may overlap: its
// stairs).
//  - at(p): a vertical line through p crosses the mesh's non-vertical faces. When the nearest
//    face above p (within maxAbove) faces up, p is inside a solid and that face is its floor
//    (a sunk foot); otherwise the floor is the nearest up-facing face below it.
//  - depth(p): p is inside the solid when the faces above it that face up outnumber those
//    that face down (the winding number along a vertical ray: each shell holding p adds one).
//    Its depth is the distance to the nearest face point on the solid's outside (a point just
//    off that face, along its normal, is in no shell): a foot in a riser reads its depth into
//    the riser, one beside a step reads 0, and faces between overlapping shells are skipped.

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/fit/floor_height.h"
#include "core/pointcloud/triangle_mesh.h"

namespace s4d::fit {

struct MeshFloorOptions {
  double cellSize = 0.25;    // metres: horizontal grid of the faces
  double maxAbove = 0.30;    // metres: a floor deeper above a point is not its floor
  double maxBelow = 2.0;     // metres: a floor farther below is not found
  double minNormalZ = 0.05;  // faces steeper than this (|n.z| below) are walls for at()
  double maxDepth = 0.30;    // metres: depth() searches surfaces this far; deeper reads this
};

class MeshFloor : public FloorHeight {
 public:
  // Throws InvalidArgument for face indices out of range or bad options.
  explicit MeshFloor(const TriangleMesh& mesh, const MeshFloorOptions& options = {});
  std::optional<double> at(const Eigen::Vector3d& p) const override;
  std::optional<double> depth(const Eigen::Vector3d& p) const override;
  // True when p lies inside some shell of the mesh.
  bool inside(const Eigen::Vector3d& p) const;
  std::size_t faces() const { return faces_.size(); }

 private:
  struct Face {
    std::array<Eigen::Vector3d, 3> v;
    Eigen::Vector3d normal;  // unit, outward
    bool floor = true;       // not steeper than minNormalZ: at() uses it
  };
  using Key = std::int64_t;
  Key keyOf(std::int64_t x, std::int64_t y) const { return (x << 32) ^ (y & 0xffffffff); }
  const std::vector<std::uint32_t>* cellAt(double x, double y) const;

  MeshFloorOptions o_;
  std::vector<Face> faces_;
  std::unordered_map<Key, std::vector<std::uint32_t>> cells_;
};

}  // namespace s4d::fit
