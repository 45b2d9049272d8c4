#include "core/fit/mesh_floor.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/base/error.h"

namespace s4d::fit {
namespace {

// Height of the face's plane at (x, y) when (x, y) lies in the face's projection.
std::optional<double> heightAt(const std::array<Eigen::Vector3d, 3>& v, double x, double y) {
  const double x0 = v[0].x(), y0 = v[0].y();
  const double ax = v[1].x() - x0, ay = v[1].y() - y0, bx = v[2].x() - x0, by = v[2].y() - y0;
  const double det = ax * by - ay * bx;
  if (std::abs(det) < 1e-14) return std::nullopt;
  const double px = x - x0, py = y - y0;
  const double s = (px * by - py * bx) / det, t = (ax * py - ay * px) / det;
  constexpr double kEps = 1e-9;  // a point on a shared edge belongs to both faces
  if (s < -kEps || t < -kEps || s + t > 1 + kEps) return std::nullopt;
  return v[0].z() + s * (v[1].z() - v[0].z()) + t * (v[2].z() - v[0].z());
}

}  // namespace

MeshFloor::MeshFloor(const TriangleMesh& mesh, const MeshFloorOptions& options) : o_(options) {
  if (!(o_.cellSize > 0) || !(o_.maxAbove >= 0) || !(o_.maxBelow >= 0))
    throw InvalidArgument("mesh floor: cell size must be > 0, bounds >= 0");
  if (!mesh.indicesValid()) throw InvalidArgument("mesh floor: a face names a missing vertex");
  for (const auto& f : mesh.faces) {
    Face face;
    for (int k = 0; k < 3; ++k) face.v[k] = mesh.vertices[f[k]].cast<double>();
    if (!face.v[0].allFinite() || !face.v[1].allFinite() || !face.v[2].allFinite()) continue;
    const Eigen::Vector3d n = (face.v[1] - face.v[0]).cross(face.v[2] - face.v[0]);
    if (!(n.norm() > 0) || std::abs(n.z()) < o_.minNormalZ * n.norm()) continue;
    face.up = n.z() > 0;
    const auto id = static_cast<std::uint32_t>(faces_.size());
    faces_.push_back(face);
    double lx = face.v[0].x(), hx = lx, ly = face.v[0].y(), hy = ly;
    for (const auto& v : face.v) {
      lx = std::min(lx, v.x()), hx = std::max(hx, v.x());
      ly = std::min(ly, v.y()), hy = std::max(hy, v.y());
    }
    const auto cx0 = static_cast<std::int64_t>(std::floor(lx / o_.cellSize));
    const auto cx1 = static_cast<std::int64_t>(std::floor(hx / o_.cellSize));
    const auto cy0 = static_cast<std::int64_t>(std::floor(ly / o_.cellSize));
    const auto cy1 = static_cast<std::int64_t>(std::floor(hy / o_.cellSize));
    for (auto x = cx0; x <= cx1; ++x)
      for (auto y = cy0; y <= cy1; ++y) cells_[keyOf(x, y)].push_back(id);
  }
}

std::optional<double> MeshFloor::at(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) return std::nullopt;
  const auto it = cells_.find(keyOf(static_cast<std::int64_t>(std::floor(p.x() / o_.cellSize)),
                                    static_cast<std::int64_t>(std::floor(p.y() / o_.cellSize))));
  if (it == cells_.end()) return std::nullopt;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double above = kInf, below = -kInf;  // nearest crossing above p, nearest up face below
  bool aboveUp = false;
  for (const std::uint32_t id : it->second) {
    const Face& f = faces_[id];
    const auto z = heightAt(f.v, p.x(), p.y());
    if (!z) continue;
    if (*z > p.z()) {
      // On a tie an up face wins: a box standing on the ground has its bottom there too.
      if (*z < above || (*z == above && f.up)) above = *z, aboveUp = f.up;
    } else if (f.up && *z > below) {
      below = *z;
    }
  }
  if (aboveUp && above - p.z() <= o_.maxAbove) return above;
  if (p.z() - below <= o_.maxBelow) return below;
  return std::nullopt;
}

}  // namespace s4d::fit
