#pragma once
// A triangle mesh (scene mesh, SMPL body): vertices, triangles as vertex indices, optional
// per-vertex colours. Polygons read from files are split into triangle fans.

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace s4d {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<std::uint32_t, 3>> faces;
  std::vector<std::uint32_t> colors;  // optional: packed 0x00RRGGBB, one per vertex

  bool hasColors() const { return !colors.empty(); }
  // True when every face index names an existing vertex.
  bool indicesValid() const {
    for (const auto& f : faces)
      for (std::uint32_t v : f)
        if (v >= vertices.size()) return false;
    return true;
  }
};

}  // namespace s4d
