#include "core/overlay/overlay_mesh.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace s4d::overlay {
namespace {

struct ProjectedVertices {
  std::vector<Eigen::Vector2f> pixel;
  std::vector<float> depth;  // < 0: not projected
};

ProjectedVertices projectAll(const OverlayCamera& camera, const VertexMatrix& v) {
  ProjectedVertices out;
  out.pixel.resize(static_cast<std::size_t>(v.rows()));
  out.depth.assign(static_cast<std::size_t>(v.rows()), -1.0f);
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    double depth = 0;
    const auto p = camera.project(v.row(i).transpose(), &depth);
    if (!p) continue;
    out.pixel[static_cast<std::size_t>(i)] = p->cast<float>();
    out.depth[static_cast<std::size_t>(i)] = static_cast<float>(depth);
  }
  return out;
}

}  // namespace

std::vector<std::array<int, 2>> meshEdges(const FaceMatrix& faces) {
  std::vector<std::array<int, 2>> edges;
  edges.reserve(static_cast<std::size_t>(faces.rows()) * 3);
  for (Eigen::Index f = 0; f < faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = faces(f, k), b = faces(f, (k + 1) % 3);
      edges.push_back({std::min(a, b), std::max(a, b)});
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

std::vector<Segment2d> projectWireframe(const OverlayCamera& camera, const VertexMatrix& vertices,
                                        const std::vector<std::array<int, 2>>& edges, Rgb colour) {
  const ProjectedVertices pv = projectAll(camera, vertices);
  std::vector<Segment2d> out;
  out.reserve(edges.size());
  const auto n = static_cast<int>(pv.depth.size());
  for (const auto& e : edges) {
    if (e[0] < 0 || e[1] < 0 || e[0] >= n || e[1] >= n) continue;
    if (pv.depth[e[0]] < 0 || pv.depth[e[1]] < 0) continue;
    out.push_back({pv.pixel[e[0]], pv.pixel[e[1]], colour});
  }
  return out;
}

std::vector<Triangle2d> projectFilledMesh(const OverlayCamera& camera, const VertexMatrix& vertices,
                                          const FaceMatrix& faces, Rgb colour) {
  const ProjectedVertices pv = projectAll(camera, vertices);
  const Eigen::Isometry3d& pose = camera.pose();
  struct Item {
    float depth;
    Triangle2d tri;
  };
  std::vector<Item> items;
  items.reserve(static_cast<std::size_t>(faces.rows()) / 2);
  const auto n = static_cast<int>(pv.depth.size());
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const int a = faces(f, 0), b = faces(f, 1), c = faces(f, 2);
    if (std::min({a, b, c}) < 0 || std::max({a, b, c}) >= n) continue;
    if (pv.depth[a] < 0 || pv.depth[b] < 0 || pv.depth[c] < 0) continue;
    // Shade by how squarely the face looks at the camera; drop faces turned away.
    const Eigen::Vector3d pa = pose * vertices.row(a).transpose().eval();
    const Eigen::Vector3d pb = pose * vertices.row(b).transpose().eval();
    const Eigen::Vector3d pc = pose * vertices.row(c).transpose().eval();
    const Eigen::Vector3d normal = (pb - pa).cross(pc - pa);
    const Eigen::Vector3d centre = (pa + pb + pc) / 3.0;
    const double len = normal.norm() * centre.norm();
    if (!(len > 0)) continue;
    const double facing = -normal.dot(centre) / len;  // counter-clockwise faces outwards
    if (facing <= 0) continue;
    const double shade = 0.35 + 0.65 * facing;
    auto scaled = [shade](std::uint8_t x) {
      return static_cast<std::uint8_t>(std::lround(x * shade));
    };
    Item item{static_cast<float>(centre.z()),
              {{pv.pixel[a], pv.pixel[b], pv.pixel[c]},
               {scaled(colour.r), scaled(colour.g), scaled(colour.b)}}};
    items.push_back(item);
  }
  std::sort(items.begin(), items.end(),
            [](const Item& x, const Item& y) { return x.depth > y.depth; });
  std::vector<Triangle2d> out;
  out.reserve(items.size());
  for (const auto& it : items) out.push_back(it.tri);
  return out;
}

}  // namespace s4d::overlay
