#pragma once
// A bounding volume hierarchy over a triangle mesh for fast ray casting (the performer's
// mesh is rebuilt every LiDAR frame, so construction is a cheap median split).

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace s4d::synth {

struct TriangleHit {
  double distance = 0;
  std::uint32_t face = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // geometric, facing against the ray
};

class TriangleBvh {
 public:
  TriangleBvh() = default;
  // Keeps references to neither argument: the triangles are copied into leaf order.
  TriangleBvh(const std::vector<Eigen::Vector3f>& vertices,
              const std::vector<std::array<std::uint32_t, 3>>& faces);

  std::optional<TriangleHit> intersect(const Eigen::Vector3d& origin,
                                       const Eigen::Vector3d& direction, double tMin,
                                       double tMax) const;
  bool empty() const { return nodes_.empty(); }
  Eigen::AlignedBox3f bounds() const;

 private:
  struct Node {
    Eigen::Vector3f lo, hi;
    std::uint32_t first = 0, count = 0;  // leaf: range in tris_; inner: count == 0
    std::uint32_t right = 0;             // inner: index of the right child (left = this + 1)
  };
  struct Tri {
    Eigen::Vector3f a, e1, e2;
    std::uint32_t face;
  };
  std::uint32_t build(std::vector<std::uint32_t>& order, std::uint32_t begin, std::uint32_t end,
                      const std::vector<Eigen::Vector3f>& centroids,
                      const std::vector<Eigen::AlignedBox3f>& boxes);

  std::vector<Node> nodes_;
  std::vector<Tri> tris_;
};

}  // namespace s4d::synth
