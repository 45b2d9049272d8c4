#include "core/synth/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace s4d::synth {
namespace {

// Slab test in the box's own frame.
std::optional<RayHit> intersectBox(const OrientedBox& b, const Eigen::Vector3d& o,
                                   const Eigen::Vector3d& d, double tMin, double tMax) {
  const Eigen::Vector3d lo = b.axes.transpose() * (o - b.center);
  const Eigen::Vector3d ld = b.axes.transpose() * d;
  double t0 = tMin, t1 = tMax;
  int enterAxis = -1;
  double enterSign = 0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(ld[k]) < 1e-15) {
      if (std::abs(lo[k]) > b.halfExtent[k]) return std::nullopt;
      continue;
    }
    const double inv = 1.0 / ld[k];
    double ta = (-b.halfExtent[k] - lo[k]) * inv;
    double tb = (b.halfExtent[k] - lo[k]) * inv;
    double sign = -1;  // entering through the -k face when ta < tb
    if (ta > tb) {
      std::swap(ta, tb);
      sign = 1;
    }
    if (ta > t0) {
      t0 = ta;
      enterAxis = k;
      enterSign = sign;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::nullopt;
  }
  if (enterAxis < 0) return std::nullopt;  // origin inside the box: no surface in front
  RayHit hit;
  hit.distance = t0;
  hit.normal = b.axes.col(enterAxis) * enterSign;
  hit.color = b.color;
  return hit;
}

std::optional<RayHit> intersectCylinder(const VerticalCylinder& c, const Eigen::Vector3d& o,
                                        const Eigen::Vector3d& d, double tMin, double tMax) {
  std::optional<RayHit> best;
  const double ox = o.x() - c.axisXY.x(), oy = o.y() - c.axisXY.y();
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-15) {
    const double bq = 2 * (ox * d.x() + oy * d.y());
    const double cq = ox * ox + oy * oy - c.radius * c.radius;
    const double disc = bq * bq - 4 * a * cq;
    if (disc >= 0) {
      const double t = (-bq - std::sqrt(disc)) / (2 * a);  // outer side only
      const double z = o.z() + t * d.z();
      if (t > tMin && t < tMax && z >= c.zMin && z <= c.zMax) {
        RayHit h;
        h.distance = t;
        h.normal = Eigen::Vector3d(ox + t * d.x(), oy + t * d.y(), 0).normalized();
        h.color = c.color;
        best = h;
      }
    }
  }
  for (const double zc : {c.zMax, c.zMin}) {
    if (std::abs(d.z()) < 1e-15) break;
    const double t = (zc - o.z()) / d.z();
    if (t <= tMin || t >= tMax || (best && t >= best->distance)) continue;
    const double x = ox + t * d.x(), y = oy + t * d.y();
    if (x * x + y * y > c.radius * c.radius) continue;
    const bool top = zc == c.zMax;
    if ((top && d.z() > 0) || (!top && d.z() < 0)) continue;  // caps seen from outside only
    RayHit h;
    h.distance = t;
    h.normal = Eigen::Vector3d(0, 0, top ? 1 : -1);
    h.color = c.color;
    best = h;
  }
  return best;
}

std::uint32_t shade(std::uint32_t c, double f) {
  auto ch = [&](int s) {
    return static_cast<std::uint32_t>(std::clamp(((c >> s) & 0xff) * f, 0.0, 255.0)) << s;
  };
  return ch(16) | ch(8) | ch(0);
}

void addQuadGrid(FaceColoredMesh& m, const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                 const Eigen::Vector3d& v, double maxEdge, std::uint32_t color, bool checker) {
  const int nu = std::max(1, static_cast<int>(std::ceil(u.norm() / maxEdge)));
  const int nv = std::max(1, static_cast<int>(std::ceil(v.norm() / maxEdge)));
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i)
      m.vertices.push_back((origin + u * (double(i) / nu) + v * (double(j) / nv)).cast<float>());
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const std::uint32_t p00 = base + j * (nu + 1) + i, p10 = p00 + 1, p01 = p00 + nu + 1,
                          p11 = p01 + 1;
      const std::uint32_t c = checker && ((i + j) & 1) ? shade(color, 0.72) : color;
      m.faces.push_back({p00, p10, p11});
      m.faces.push_back({p00, p11, p01});
      m.faceColors.push_back(c);
      m.faceColors.push_back(c);
    }
}

}  // namespace

std::optional<RayHit> Scene::intersect(const Eigen::Vector3d& origin,
                                       const Eigen::Vector3d& direction, double tMin,
                                       double tMax) const {
  std::optional<RayHit> best;
  int index = 0;
  auto consider = [&](std::optional<RayHit> h) {
    if (h && (!best || h->distance < best->distance)) {
      best = h;
      best->primitive = index;
    }
    ++index;
  };
  for (const auto& b : boxes)
    consider(intersectBox(b, origin, direction, tMin, best ? best->distance : tMax));
  for (const auto& c : cylinders)
    consider(intersectCylinder(c, origin, direction, tMin, best ? best->distance : tMax));
  return best;
}

double Scene::heightAt(double x, double y, double below) const {
  const auto hit = intersect({x, y, below}, {0, 0, -1}, 0.0, below + 100.0);
  return hit ? below - hit->distance : 0.0;
}

bool Scene::inside(const Eigen::Vector3d& p, int exclude, double margin) const {
  int index = 0;
  for (const auto& b : boxes) {
    if (index++ == exclude) continue;
    const Eigen::Vector3d l = b.axes.transpose() * (p - b.center);
    if ((l.cwiseAbs() - b.halfExtent).maxCoeff() < -margin) return true;
  }
  for (const auto& c : cylinders) {
    if (index++ == exclude) continue;
    if ((p.head<2>() - c.axisXY).norm() < c.radius - margin && p.z() > c.zMin + margin &&
        p.z() < c.zMax - margin)
      return true;
  }
  return false;
}

FaceColoredMesh Scene::triangulate(double maxEdge) const {
  FaceColoredMesh m;
  for (const auto& b : boxes) {
    for (int k = 0; k < 3; ++k)
      for (const double s : {1.0, -1.0}) {
        const Eigen::Vector3d n = b.axes.col(k) * s;
        // u x v must equal n (outward, counter-clockwise faces).
        Eigen::Vector3d u = b.axes.col((k + 1) % 3) * b.halfExtent[(k + 1) % 3];
        Eigen::Vector3d v = b.axes.col((k + 2) % 3) * b.halfExtent[(k + 2) % 3];
        if (s < 0) std::swap(u, v);
        const Eigen::Vector3d origin = b.center + n * b.halfExtent[k] - u - v;
        const bool top = n.z() > 0.9;
        addQuadGrid(m, origin, 2 * u, 2 * v, maxEdge, b.color, b.checker && top);
      }
  }
  constexpr int kSides = 16;
  for (const auto& c : cylinders) {
    const auto base = static_cast<std::uint32_t>(m.vertices.size());
    const int rings = std::max(1, static_cast<int>(std::ceil((c.zMax - c.zMin) / maxEdge)));
    for (int r = 0; r <= rings; ++r)
      for (int s = 0; s < kSides; ++s) {
        const double a = 2 * M_PI * s / kSides;
        m.vertices.emplace_back(c.axisXY.x() + c.radius * std::cos(a),
                                c.axisXY.y() + c.radius * std::sin(a),
                                c.zMin + (c.zMax - c.zMin) * r / rings);
      }
    for (int r = 0; r < rings; ++r)
      for (int s = 0; s < kSides; ++s) {
        const std::uint32_t a = base + r * kSides + s, b2 = base + r * kSides + (s + 1) % kSides;
        m.faces.push_back({a, b2, b2 + kSides});
        m.faces.push_back({a, b2 + kSides, a + kSides});
        m.faceColors.push_back(c.color);
        m.faceColors.push_back(c.color);
      }
    const auto top = static_cast<std::uint32_t>(m.vertices.size());
    m.vertices.emplace_back(c.axisXY.x(), c.axisXY.y(), c.zMax);
    for (int s = 0; s < kSides; ++s) {
      m.faces.push_back({top, base + rings * kSides + s, base + rings * kSides + (s + 1) % kSides});
      m.faceColors.push_back(c.color);
    }
  }
  return m;
}

Scene buildDefaultScene(const SceneLayout& L) {
  Scene scene;
  auto aabb = [&](Eigen::Vector3d lo, Eigen::Vector3d hi, std::uint32_t color,
                  bool checker = false) {
    OrientedBox b;
    b.center = (lo + hi) / 2;
    b.halfExtent = (hi - lo) / 2;
    b.color = color;
    b.checker = checker;
    scene.boxes.push_back(b);
  };
  // Ground first: its top is z = 0.
  aabb({8 - L.groundHalfSize, 4 - L.groundHalfSize, -0.2},
       {8 + L.groundHalfSize, 4 + L.groundHalfSize, 0.0}, 0x8a8a7e, true);
  const double tread = (L.stairsX1 - L.stairsX0) / L.stairSteps;
  const double rise = L.platformHeight / L.stairSteps;
  for (int i = 0; i < L.stairSteps; ++i)
    aabb({L.stairsX0 + i * tread, L.stairsY0, 0.0}, {L.stairsX1, L.stairsY1, (i + 1) * rise},
         (i & 1) ? 0xb07050 : 0xa06448);
  aabb({L.stairsX1, L.stairsY0, 0.0}, {L.platformX1, L.stairsY1, L.platformHeight}, 0x9c8d7a);
  {
    // Ramp: a slab whose top runs from the platform edge down to the ground.
    const double run = L.rampX1 - L.platformX1, slope = std::atan2(L.platformHeight, run);
    const double length = std::hypot(run, L.platformHeight), thickness = 0.2;
    OrientedBox r;
    r.axes.col(0) = Eigen::Vector3d(std::cos(slope), 0, -std::sin(slope));
    r.axes.col(1) = Eigen::Vector3d::UnitY();
    r.axes.col(2) = Eigen::Vector3d(std::sin(slope), 0, std::cos(slope));
    const Eigen::Vector3d topMid((L.platformX1 + L.rampX1) / 2, (L.stairsY0 + L.stairsY1) / 2,
                                 L.platformHeight / 2);
    r.center = topMid - r.axes.col(2) * (thickness / 2);
    r.halfExtent = Eigen::Vector3d(length / 2, (L.stairsY1 - L.stairsY0) / 2, thickness / 2);
    r.color = 0x8f9aa6;
    scene.boxes.push_back(r);
  }
  aabb({-6.0, 13.0, 0.0}, {24.0, 13.3, 3.0}, 0xb55a3c);  // back wall
  aabb({-6.3, -8.0, 0.0}, {-6.0, 13.3, 2.5}, 0xc8c0b0);  // side wall
  aabb({3.0, -3.4, 0.0}, {3.8, -2.6, 0.8}, 0xc89b4b);    // crates
  {
    OrientedBox b;
    b.center = {5.2, -3.2, 0.3};
    b.halfExtent = {0.3, 0.3, 0.3};
    b.axes = Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    b.color = 0xd2a65e;
    scene.boxes.push_back(b);
  }
  aabb({15.0, 0.7, 0.0}, {16.0, 1.3, 0.7}, 0x5b7c99);
  for (const Eigen::Vector2d& xy : {Eigen::Vector2d(-2, 9), Eigen::Vector2d(21, -4),
                                    Eigen::Vector2d(11, -6), Eigen::Vector2d(1, -6)}) {
    scene.cylinders.push_back({xy, 0.0, 3.0, 0.18, 0x6b4f2a});  // trunk
    scene.cylinders.push_back({xy, 2.4, 4.4, 1.1, 0x3f7a35});   // crown
  }
  return scene;
}

}  // namespace s4d::synth
