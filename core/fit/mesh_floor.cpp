#include "core/fit/mesh_floor.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/base/error.h"

namespace s4d::fit {
namespace {

// Barycentric (s, t) of (x, y) in the face's projection, or nullopt when degenerate.
std::optional<std::pair<double, double>> barycentric(const std::array<Eigen::Vector3d, 3>& v,
                                                     double x, double y) {
  const double x0 = v[0].x(), y0 = v[0].y();
  const double ax = v[1].x() - x0, ay = v[1].y() - y0, bx = v[2].x() - x0, by = v[2].y() - y0;
  const double det = ax * by - ay * bx;
  if (std::abs(det) < 1e-14) return std::nullopt;
  const double px = x - x0, py = y - y0;
  return std::make_pair((px * by - py * bx) / det, (ax * py - ay * px) / det);
}

double heightOf(const std::array<Eigen::Vector3d, 3>& v, double s, double t) {
  return v[0].z() + s * (v[1].z() - v[0].z()) + t * (v[2].z() - v[0].z());
}

// Height of the face's plane at (x, y) when (x, y) lies in the face's projection.
std::optional<double> heightAt(const std::array<Eigen::Vector3d, 3>& v, double x, double y) {
  const auto st = barycentric(v, x, y);
  if (!st) return std::nullopt;
  const auto [s, t] = *st;
  constexpr double kEps = 1e-9;  // a point on a shared edge belongs to both faces
  if (s < -kEps || t < -kEps || s + t > 1 + kEps) return std::nullopt;
  return heightOf(v, s, t);
}

// Closest point of triangle (a, b, c) to p, by the region p projects into.
Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Closest point of segment [a, b] to p.
Eigen::Vector3d closestOnSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                 const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (!(len2 > 0)) return a;
  return a + ab * std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
}

// The segment where triangle g crosses triangle f (f's plane cuts g, the cut clipped to f),
// or nullopt when they do not cross or are coplanar.
std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> crossing(
    const std::array<Eigen::Vector3d, 3>& f, const Eigen::Vector3d& nf,
    const std::array<Eigen::Vector3d, 3>& g) {
  std::array<double, 3> d;
  for (int k = 0; k < 3; ++k) d[k] = nf.dot(g[k] - f[0]);
  constexpr double kOn = 1e-9;
  std::vector<Eigen::Vector3d> cut;
  for (int k = 0; k < 3; ++k) {
    const int l = (k + 1) % 3;
    if (std::abs(d[k]) <= kOn) cut.push_back(g[k]);
    if ((d[k] < -kOn && d[l] > kOn) || (d[k] > kOn && d[l] < -kOn))
      cut.push_back(g[k] + (g[l] - g[k]) * (d[k] / (d[k] - d[l])));
  }
  if (cut.size() != 2) return std::nullopt;  // no cut, or coplanar
  const Eigen::Vector3d a = cut[0], b = cut[1];
  // Clip [a, b] to f: inside every edge's inward half-plane.
  double t0 = 0, t1 = 1;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d inward = nf.cross(f[(k + 1) % 3] - f[k]);
    const double da = inward.dot(a - f[k]), db = inward.dot(b - f[k]);
    if (da < 0 && db < 0) return std::nullopt;
    if (da < 0) t0 = std::max(t0, da / (da - db));
    if (db < 0) t1 = std::min(t1, da / (da - db));
  }
  if (t0 > t1) return std::nullopt;
  const Eigen::Vector3d ab = b - a;
  return std::make_pair(a + t0 * ab, a + t1 * ab);
}

// The inside test's ray starts a hair off p so it never runs along a shared edge (the
// generator's vertices sit on round coordinates); such a crossing would count twice.
constexpr double kJitterX = 1.3e-7, kJitterY = 2.9e-7;
// Metres off a face along its normal where the outside is probed: above the float rounding
// of coincident faces of touching shells, below any depth worth reporting.
constexpr double kProbe = 1e-4;
// Metres of the inside test's ray: shells open underneath (the generator's tree crowns
// have no bottom face) far above a foot are not crossed.
constexpr double kRayLength = 2.0;

}  // namespace

MeshFloor::MeshFloor(const TriangleMesh& mesh, const MeshFloorOptions& options) : o_(options) {
  if (!(o_.cellSize > 0) || !(o_.maxAbove >= 0) || !(o_.maxBelow >= 0) || !(o_.maxDepth > 0))
    throw InvalidArgument("mesh floor: cell size and depth must be > 0, bounds >= 0");
  if (!mesh.indicesValid()) throw InvalidArgument("mesh floor: a face names a missing vertex");
  for (const auto& f : mesh.faces) {
    Face face;
    for (int k = 0; k < 3; ++k) face.v[k] = mesh.vertices[f[k]].cast<double>();
    if (!face.v[0].allFinite() || !face.v[1].allFinite() || !face.v[2].allFinite()) continue;
    const Eigen::Vector3d n = (face.v[1] - face.v[0]).cross(face.v[2] - face.v[0]);
    if (!(n.norm() > 0)) continue;
    face.normal = n.normalized();
    face.floor = std::abs(face.normal.z()) >= o_.minNormalZ;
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

const std::vector<std::uint32_t>* MeshFloor::cellAt(double x, double y) const {
  const auto it = cells_.find(keyOf(static_cast<std::int64_t>(std::floor(x / o_.cellSize)),
                                    static_cast<std::int64_t>(std::floor(y / o_.cellSize))));
  return it == cells_.end() ? nullptr : &it->second;
}

std::optional<double> MeshFloor::at(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) return std::nullopt;
  const auto* cell = cellAt(p.x(), p.y());
  if (!cell) return std::nullopt;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double above = kInf, below = -kInf;  // nearest crossing above p, nearest up face below
  bool aboveUp = false;
  for (const std::uint32_t id : *cell) {
    const Face& f = faces_[id];
    if (!f.floor) continue;
    const auto z = heightAt(f.v, p.x(), p.y());
    if (!z) continue;
    const bool up = f.normal.z() > 0;
    if (*z > p.z()) {
      // On a tie an up face wins: a box standing on the ground has its bottom there too.
      if (*z < above || (*z == above && up)) above = *z, aboveUp = up;
    } else if (up && *z > below) {
      below = *z;
    }
  }
  if (aboveUp && above - p.z() <= o_.maxAbove) return above;
  if (p.z() - below <= o_.maxBelow) return below;
  return std::nullopt;
}

bool MeshFloor::inside(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) return false;
  const double x = p.x() + kJitterX, y = p.y() + kJitterY;
  const auto* cell = cellAt(x, y);
  if (!cell) return false;
  int winding = 0;  // shells whose top is above p minus those whose bottom is
  for (const std::uint32_t id : *cell) {
    const Face& f = faces_[id];
    if (f.normal.z() == 0) continue;
    const auto st = barycentric(f.v, x, y);
    if (!st || st->first <= 0 || st->second <= 0 || st->first + st->second >= 1) continue;
    const double z = heightOf(f.v, st->first, st->second);
    if (z > p.z() && z - p.z() <= kRayLength) winding += f.normal.z() > 0 ? 1 : -1;
  }
  return winding > 0;
}

std::optional<double> MeshFloor::depth(const Eigen::Vector3d& p) const {
  if (!p.allFinite() || !cellAt(p.x(), p.y())) return std::nullopt;
  if (!inside(p)) return 0.0;
  // Faces near p, nearest first; the first whose outside is free is the solid's surface.
  std::vector<std::uint32_t> ids;
  const int span = static_cast<int>(std::ceil(o_.maxDepth / o_.cellSize));
  const auto cx = static_cast<std::int64_t>(std::floor(p.x() / o_.cellSize));
  const auto cy = static_cast<std::int64_t>(std::floor(p.y() / o_.cellSize));
  for (std::int64_t x = cx - span; x <= cx + span; ++x)
    for (std::int64_t y = cy - span; y <= cy + span; ++y) {
      const auto it = cells_.find(keyOf(x, y));
      if (it != cells_.end()) ids.insert(ids.end(), it->second.begin(), it->second.end());
    }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  struct Candidate {
    double distance;
    std::uint32_t face;
    bool exposed;  // a point just off the closest point, along the normal, is outside
  };
  std::vector<Candidate> near;
  for (const std::uint32_t id : ids) {
    const Face& f = faces_[id];
    const Eigen::Vector3d c = closestOnTriangle(p, f.v[0], f.v[1], f.v[2]);
    const double d = (c - p).norm();
    if (d <= o_.maxDepth) near.push_back({d, id, false});
  }
  std::sort(near.begin(), near.end(),
            [](const Candidate& a, const Candidate& b) { return a.distance < b.distance; });
  double best = o_.maxDepth;
  for (Candidate& c : near) {
    const Face& f = faces_[c.face];
    const Eigen::Vector3d q = closestOnTriangle(p, f.v[0], f.v[1], f.v[2]);
    c.exposed = !inside(q + kProbe * f.normal);
    if (c.exposed) {
      best = c.distance;
      break;
    }
  }
  // A face whose nearest point is covered by another shell may still be bare nearer than
  // `best` beside it (a tread sunk into where the next riser stands): the bare part ends
  // where another face crosses it, so the nearest points of those crossings are tried too.
  for (const Candidate& cf : near) {
    if (cf.distance >= best || cf.exposed) break;
    const Face& f = faces_[cf.face];
    for (const Candidate& cg : near) {
      if (cg.distance >= best) break;
      if (cg.face == cf.face) continue;
      const Face& g = faces_[cg.face];
      const auto seg = crossing(f.v, f.normal, g.v);
      if (!seg) continue;
      const Eigen::Vector3d q = closestOnSegment(p, seg->first, seg->second);
      const double d = (q - p).norm();
      if (d < best && !inside(q + kProbe * (f.normal + g.normal))) best = d;
    }
  }
  return best;
}

}  // namespace s4d::fit
