#pragma once
// The floor under a point from a scene mesh whose faces wind outward (floor_height.h): a
// vertical line through the point crosses the mesh's non-vertical faces. When the nearest
// face above the point (within maxAbove) faces up, the point is inside a solid and that face
// is its floor (a sunk foot); otherwise the floor is the nearest up-facing face below it.
// Exact for the generator's scene_mesh.ply (boxes that may overlap, such as its stairs).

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
  double minNormalZ = 0.05;  // faces steeper than this (|n.z| below) are walls: skipped
};

class MeshFloor : public FloorHeight {
 public:
  // Throws InvalidArgument for face indices out of range or bad options.
  explicit MeshFloor(const TriangleMesh& mesh, const MeshFloorOptions& options = {});
  std::optional<double> at(const Eigen::Vector3d& p) const override;
  std::size_t faces() const { return faces_.size(); }

 private:
  struct Face {
    std::array<Eigen::Vector3d, 3> v;
    bool up = true;  // outward normal points up
  };
  using Key = std::int64_t;
  Key keyOf(std::int64_t x, std::int64_t y) const { return (x << 32) ^ (y & 0xffffffff); }

  MeshFloorOptions o_;
  std::vector<Face> faces_;
  std::unordered_map<Key, std::vector<std::uint32_t>> cells_;
};

}  // namespace s4d::fit
