#include "core/mapping/tsdf_volume.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <unordered_map>

#include "core/base/error.h"

namespace s4d::mapping {

void TsdfOptions::check() const {
  const auto bad = [](const char* field, const char* why) {
    throw InvalidArgument(std::string("mesh option ") + field + ": " + why);
  };
  if (!(voxelSize >= 0.005 && voxelSize <= 10)) bad("voxelSize", "must be in [0.005, 10] m");
  if (!(truncation >= 0 && std::isfinite(truncation))) bad("truncation", "must be >= 0");
  if (truncation > 0 && truncation < voxelSize) bad("truncation", "must be >= the voxel size");
  if (rayStride < 1) bad("rayStride", "must be >= 1");
  if (!(minWeight > 0)) bad("minWeight", "must be > 0");
  if (maxVoxels < 1) bad("maxVoxels", "must be >= 1");
}

TsdfVolume::TsdfVolume(const TsdfOptions& options)
    : options_(options),
      inv_(1.0 / options.voxelSize),
      trunc_(options.truncationDistance()),
      rayStride_(static_cast<std::size_t>(std::max(1, options.rayStride))),
      table_("mesh volume", options.maxVoxels) {
  options_.check();
}

void TsdfVolume::integrateRay(const Eigen::Vector3d& sensor, const Eigen::Vector3d& point) {
  if (!point.allFinite()) return;
  const Eigen::Vector3d ray = point - sensor;
  const double length = ray.norm();
  if (length < 1e-6) return;
  const Eigen::Vector3d dir = ray / length;
  const double near = std::max(0.0, length - trunc_), far = length + trunc_;
  const double size = options_.voxelSize;
  traverseVoxels(
      sensor + dir * near, sensor + dir * far, inv_,
      [&](std::int64_t x, std::int64_t y, std::int64_t z) {
        const std::uint64_t key = packVoxel(x, y, z);
        if (key == kNoVoxel) return true;
        const Eigen::Vector3d center =
            (Eigen::Vector3d(double(x), double(y), double(z)) + Eigen::Vector3d::Constant(0.5)) *
            size;
        // Distance along the ray from the sample to the return (the projective SDF).
        const double sdf = length - (center - sensor).dot(dir);
        if (sdf < -trunc_) return true;
        const float d = static_cast<float>(std::min(1.0, sdf / trunc_));
        TsdfSample& s = table_.insert(key);
        s.distance = (s.distance * s.weight + d) / (s.weight + 1.0f);
        s.weight += 1.0f;
        return true;
      });
}

namespace {

struct EdgeKey {
  std::uint64_t a, b;
  bool operator==(const EdgeKey& o) const { return a == o.a && b == o.b; }
};
struct EdgeHash {
  std::size_t operator()(const EdgeKey& e) const {
    return std::hash<std::uint64_t>()(e.a * 0x9e3779b97f4a7c15ull ^ (e.b + 0x632be59bd9b4e019ull));
  }
};

// Corner c of a cube: bit 0 = +x, bit 1 = +y, bit 2 = +z. The six tetrahedra 0-a-b-7 walk
// from corner 0 to corner 7 along one axis after another.
constexpr std::array<std::array<int, 4>, 6> kTetrahedra = {
    {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}}};

class TetMesher {
 public:
  TetMesher(double voxel, TriangleMesh& mesh) : voxel_(voxel), mesh_(mesh) {}

  void cube(std::int64_t x, std::int64_t y, std::int64_t z, const std::array<float, 8>& f) {
    for (int c = 0; c < 8; ++c) {
      key_[c] = packVoxel(x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1));
      pos_[c] = (Eigen::Vector3d(double(x + (c & 1)), double(y + ((c >> 1) & 1)),
                                 double(z + ((c >> 2) & 1))) +
                 Eigen::Vector3d::Constant(0.5)) *
                voxel_;
    }
    for (const auto& t : kTetrahedra) tetrahedron(t, f);
  }

 private:
  std::uint32_t vertexOn(int c0, int c1, const std::array<float, 8>& f) {
    const EdgeKey k{std::min(key_[c0], key_[c1]), std::max(key_[c0], key_[c1])};
    const auto it = edges_.find(k);
    if (it != edges_.end()) return it->second;
    const double t = f[c0] / (f[c0] - f[c1]);
    mesh_.vertices.push_back((pos_[c0] + t * (pos_[c1] - pos_[c0])).cast<float>());
    const auto index = static_cast<std::uint32_t>(mesh_.vertices.size() - 1);
    edges_.emplace(k, index);
    return index;
  }

  // Triangle (a, b, c) turned so its normal points from `inside` towards `outside`.
  void emit(std::uint32_t a, std::uint32_t b, std::uint32_t c, const Eigen::Vector3d& inside,
            const Eigen::Vector3d& outside) {
    if (a == b || b == c || a == c) return;
    const Eigen::Vector3f n =
        (mesh_.vertices[b] - mesh_.vertices[a]).cross(mesh_.vertices[c] - mesh_.vertices[a]);
    if (n.cast<double>().dot(outside - inside) < 0) std::swap(b, c);
    mesh_.faces.push_back({a, b, c});
  }

  void tetrahedron(const std::array<int, 4>& t, const std::array<float, 8>& f) {
    int in[4], out[4], nIn = 0, nOut = 0;
    for (int c : t) (f[c] < 0 ? in[nIn++] : out[nOut++]) = c;
    if (nIn == 0 || nOut == 0) return;
    if (nIn == 1 || nOut == 1) {
      // One corner alone on its side: a triangle across its three edges.
      const bool loneInside = nIn == 1;
      const int lone = loneInside ? in[0] : out[0];
      const int* others = loneInside ? out : in;
      const std::uint32_t a = vertexOn(lone, others[0], f), b = vertexOn(lone, others[1], f),
                          c = vertexOn(lone, others[2], f);
      const Eigen::Vector3d centre = (pos_[others[0]] + pos_[others[1]] + pos_[others[2]]) / 3;
      if (loneInside)
        emit(a, b, c, pos_[lone], centre);
      else
        emit(a, b, c, centre, pos_[lone]);
      return;
    }
    // Two and two: a quad across the four edges between the sides, as two triangles.
    const std::uint32_t a = vertexOn(in[0], out[0], f), b = vertexOn(in[0], out[1], f),
                        c = vertexOn(in[1], out[1], f), d = vertexOn(in[1], out[0], f);
    const Eigen::Vector3d inside = (pos_[in[0]] + pos_[in[1]]) / 2,
                          outside = (pos_[out[0]] + pos_[out[1]]) / 2;
    emit(a, b, c, inside, outside);
    emit(a, c, d, inside, outside);
  }

  double voxel_;
  TriangleMesh& mesh_;
  std::uint64_t key_[8];
  Eigen::Vector3d pos_[8];
  std::unordered_map<EdgeKey, std::uint32_t, EdgeHash> edges_;
};

}  // namespace

TriangleMesh TsdfVolume::extractMesh(JobContext& job) const {
  TriangleMesh mesh;
  TetMesher mesher(options_.voxelSize, mesh);
  const float minWeight = options_.minWeight;
  std::size_t visited = 0;
  const std::size_t total = table_.size();
  table_.forEach([&](std::uint64_t key, const TsdfSample&) {
    if (++visited % 65536 == 0) {
      job.throwIfCancelled();
      job.reportProgress(double(visited) / double(total), "meshing");
    }
    const auto v = unpackVoxel(key);
    std::array<float, 8> f;
    bool negative = false, positive = false;
    for (int c = 0; c < 8; ++c) {
      const TsdfSample* s = sample(v[0] + (c & 1), v[1] + ((c >> 1) & 1), v[2] + ((c >> 2) & 1));
      // Unknown or truncated corners carry no surface position: skip the cube.
      if (!s || s->weight < minWeight || std::abs(s->distance) >= 0.999f) return;
      f[c] = s->distance;
      (f[c] < 0 ? negative : positive) = true;
    }
    if (negative && positive) mesher.cube(v[0], v[1], v[2], f);
  });
  return mesh;
}

}  // namespace s4d::mapping
