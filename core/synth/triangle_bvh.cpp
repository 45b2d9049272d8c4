#include "core/synth/triangle_bvh.h"

#include <Eigen/Geometry>
#include <algorithm>

namespace s4d::synth {
namespace {
constexpr std::uint32_t kLeafSize = 4;

bool hitBox(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, const Eigen::Vector3f& o,
            const Eigen::Vector3f& inv, float tMin, float tMax) {
  for (int k = 0; k < 3; ++k) {
    float t0 = (lo[k] - o[k]) * inv[k], t1 = (hi[k] - o[k]) * inv[k];
    if (t0 > t1) std::swap(t0, t1);
    tMin = std::max(tMin, t0);
    tMax = std::min(tMax, t1);
    if (tMin > tMax) return false;
  }
  return true;
}
}  // namespace

TriangleBvh::TriangleBvh(const std::vector<Eigen::Vector3f>& v,
                         const std::vector<std::array<std::uint32_t, 3>>& faces) {
  if (faces.empty()) return;
  std::vector<Eigen::Vector3f> centroids(faces.size());
  std::vector<Eigen::AlignedBox3f> boxes(faces.size());
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const auto& f = faces[i];
    boxes[i] = Eigen::AlignedBox3f(v[f[0]]);
    boxes[i].extend(v[f[1]]);
    boxes[i].extend(v[f[2]]);
    centroids[i] = (v[f[0]] + v[f[1]] + v[f[2]]) / 3.0f;
  }
  std::vector<std::uint32_t> order(faces.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  nodes_.reserve(2 * faces.size() / kLeafSize + 2);
  build(order, 0, static_cast<std::uint32_t>(order.size()), centroids, boxes);
  tris_.reserve(faces.size());
  for (const std::uint32_t i : order) {
    const auto& f = faces[i];
    tris_.push_back({v[f[0]], v[f[1]] - v[f[0]], v[f[2]] - v[f[0]], i});
  }
}

std::uint32_t TriangleBvh::build(std::vector<std::uint32_t>& order, std::uint32_t begin,
                                 std::uint32_t end, const std::vector<Eigen::Vector3f>& centroids,
                                 const std::vector<Eigen::AlignedBox3f>& boxes) {
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  Eigen::AlignedBox3f box, cbox;
  for (std::uint32_t i = begin; i < end; ++i) {
    box.extend(boxes[order[i]]);
    cbox.extend(centroids[order[i]]);
  }
  nodes_[index].lo = box.min();
  nodes_[index].hi = box.max();
  if (end - begin <= kLeafSize) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  int axis;
  cbox.diagonal().maxCoeff(&axis);
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(
      order.begin() + begin, order.begin() + mid, order.begin() + end,
      [&](std::uint32_t a, std::uint32_t b) { return centroids[a][axis] < centroids[b][axis]; });
  build(order, begin, mid, centroids, boxes);
  const std::uint32_t right = build(order, mid, end, centroids, boxes);
  nodes_[index].right = right;
  return index;
}

Eigen::AlignedBox3f TriangleBvh::bounds() const {
  if (nodes_.empty()) return {};
  return Eigen::AlignedBox3f(nodes_[0].lo, nodes_[0].hi);
}

std::optional<TriangleHit> TriangleBvh::intersect(const Eigen::Vector3d& origin,
                                                  const Eigen::Vector3d& direction, double tMin,
                                                  double tMax) const {
  if (nodes_.empty()) return std::nullopt;
  const Eigen::Vector3f o = origin.cast<float>(), d = direction.cast<float>();
  const Eigen::Vector3f inv(1.0f / d.x(), 1.0f / d.y(), 1.0f / d.z());
  float best = static_cast<float>(tMax);
  const Tri* bestTri = nullptr;
  std::uint32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (!hitBox(n.lo, n.hi, o, inv, static_cast<float>(tMin), best)) continue;
    if (n.count > 0) {
      for (std::uint32_t i = n.first; i < n.first + n.count; ++i) {
        const Tri& t = tris_[i];  // Moller-Trumbore
        const Eigen::Vector3f p = d.cross(t.e2);
        const float det = t.e1.dot(p);
        if (std::abs(det) < 1e-12f) continue;
        const float invDet = 1.0f / det;
        const Eigen::Vector3f s = o - t.a;
        const float u = s.dot(p) * invDet;
        if (u < 0 || u > 1) continue;
        const Eigen::Vector3f q = s.cross(t.e1);
        const float v = d.dot(q) * invDet;
        if (v < 0 || u + v > 1) continue;
        const float dist = t.e2.dot(q) * invDet;
        if (dist > tMin && dist < best) {
          best = dist;
          bestTri = &t;
        }
      }
    } else if (top < 62) {
      const auto self = static_cast<std::uint32_t>(&n - nodes_.data());
      stack[top++] = n.right;
      stack[top++] = self + 1;
    }
  }
  if (!bestTri) return std::nullopt;
  TriangleHit hit;
  hit.distance = best;
  hit.face = bestTri->face;
  Eigen::Vector3d nrm = bestTri->e1.cross(bestTri->e2).cast<double>().normalized();
  if (nrm.dot(direction) > 0) nrm = -nrm;
  hit.normal = nrm;
  return hit;
}

}  // namespace s4d::synth
