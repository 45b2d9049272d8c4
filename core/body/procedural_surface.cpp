// The procedural body's skeleton, implicit surface and marching-tetrahedra polygoniser.
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <Eigen/Geometry>

#include "core/body/procedural_body.h"
#include "core/body/procedural_skeleton.h"

namespace s4d {

const JointMatrix& proceduralTemplateJoints() {
  static const JointMatrix joints = [] {
    JointMatrix j;
    j << 0.000, -0.220, 0.020,   // 0 pelvis
        0.070, -0.310, 0.010,    // 1 left_hip
        -0.070, -0.310, 0.010,   // 2 right_hip
        0.000, -0.110, -0.010,   // 3 spine1
        0.105, -0.690, 0.010,    // 4 left_knee
        -0.105, -0.690, 0.010,   // 5 right_knee
        0.000, 0.030, 0.010,     // 6 spine2
        0.090, -1.090, -0.030,   // 7 left_ankle
        -0.090, -1.090, -0.030,  // 8 right_ankle
        0.000, 0.090, 0.020,     // 9 spine3
        0.115, -1.150, 0.090,    // 10 left_foot
        -0.115, -1.150, 0.090,   // 11 right_foot
        0.000, 0.290, -0.010,    // 12 neck
        0.075, 0.200, 0.000,     // 13 left_collar
        -0.075, 0.200, 0.000,    // 14 right_collar
        0.000, 0.360, 0.040,     // 15 head
        0.180, 0.230, -0.010,    // 16 left_shoulder
        -0.180, 0.230, -0.010,   // 17 right_shoulder
        0.440, 0.220, -0.030,    // 18 left_elbow
        -0.440, 0.220, -0.030,   // 19 right_elbow
        0.690, 0.225, -0.020,    // 20 left_wrist
        -0.690, 0.225, -0.020,   // 21 right_wrist
        0.775, 0.215, -0.025,    // 22 left_hand
        -0.775, 0.215, -0.025;   // 23 right_hand
    return j;
  }();
  return joints;
}

namespace procedural {
namespace {

constexpr double kBlend = 0.025;  // smooth-union radius (metres)

std::vector<Bone> makeBones() {
  const JointMatrix& J = proceduralTemplateJoints();
  auto P = [&](int j) { return Eigen::Vector3d(J.row(j).transpose()); };
  std::vector<Bone> b;
  auto bone = [&](int owner, int child, double ra, double rb, int axis = 2, double squash = 1.0) {
    b.push_back({owner, child, P(owner), P(child), ra, rb, axis, squash});
  };
  auto end = [&](int owner, Eigen::Vector3d tip, double ra, double rb, int axis, double squash) {
    b.push_back({owner, -1, P(owner), tip, ra, rb, axis, squash});
  };
  // Torso: flattened front to back.
  bone(0, 3, 0.140, 0.128, 2, 0.68);
  bone(3, 6, 0.128, 0.132, 2, 0.66);
  bone(6, 9, 0.132, 0.142, 2, 0.66);
  bone(9, 12, 0.120, 0.058, 2, 0.80);
  bone(12, 15, 0.055, 0.052);
  end(15, {0.0, 0.470, 0.035}, 0.092, 0.088, 2, 1.0);  // head
  for (int side = 0; side < 2; ++side) {
    const double sx = side == 0 ? 1.0 : -1.0;
    const int o = side;  // left joints have the smaller index of each pair
    bone(0, 1 + o, 0.100, 0.088);
    bone(1 + o, 4 + o, 0.085, 0.056);                                 // thigh
    bone(4 + o, 7 + o, 0.052, 0.038);                                 // shin
    bone(7 + o, 10 + o, 0.040, 0.034, 1, 0.70);                       // foot
    end(7 + o, {sx * 0.090, -1.150, -0.060}, 0.042, 0.032, 1, 0.85);  // heel
    end(10 + o, {sx * 0.120, -1.165, 0.165}, 0.033, 0.024, 1, 0.60);  // toes
    bone(9, 13 + o, 0.095, 0.070, 2, 0.80);
    bone(13 + o, 16 + o, 0.070, 0.058);
    bone(16 + o, 18 + o, 0.052, 0.040);                               // upper arm
    bone(18 + o, 20 + o, 0.038, 0.028);                               // forearm
    bone(20 + o, 22 + o, 0.032, 0.032, 1, 0.60);                      // palm
    end(22 + o, {sx * 0.865, 0.210, -0.025}, 0.030, 0.022, 1, 0.60);  // fingers
  }
  return b;
}

// Polynomial smooth minimum.
double smin(double a, double b) {
  const double h = std::clamp(0.5 + 0.5 * (b - a) / kBlend, 0.0, 1.0);
  return b + (a - b) * h - kBlend * h * (1.0 - h);
}

}  // namespace

const std::vector<Bone>& bones() {
  static const std::vector<Bone> b = makeBones();
  return b;
}

double boneField(const Bone& bone, const Eigen::Vector3d& x, double* tOut) {
  Eigen::Vector3d p = x - bone.a, d = bone.b - bone.a;
  p[bone.squashAxis] /= bone.squash;
  d[bone.squashAxis] /= bone.squash;
  const double t = std::clamp(p.dot(d) / d.squaredNorm(), 0.0, 1.0);
  if (tOut) *tOut = t;
  return (p - t * d).norm() - (bone.ra + t * (bone.rb - bone.ra));
}

double bodyField(const Eigen::Vector3d& x) {
  double f = 1e9;
  for (const Bone& b : bones()) f = smin(f, boneField(b, x));
  return f;
}

void polygonise(double h, VertexMatrix& vertices, FaceMatrix& faces) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const Bone& b : bones()) {
    const double r = std::max(b.ra, b.rb) + 2 * kBlend + 2 * h;
    lo = lo.cwiseMin(b.a.cwiseMin(b.b) - Eigen::Vector3d::Constant(r));
    hi = hi.cwiseMax(b.a.cwiseMax(b.b) + Eigen::Vector3d::Constant(r));
  }
  const int nx = int(std::ceil((hi.x() - lo.x()) / h)) + 1;
  const int ny = int(std::ceil((hi.y() - lo.y()) / h)) + 1;
  const int nz = int(std::ceil((hi.z() - lo.z()) / h)) + 1;
  auto id = [&](int i, int j, int k) { return (std::int64_t(k) * ny + j) * nx + i; };
  auto pos = [&](std::int64_t g) {
    const int i = int(g % nx), j = int((g / nx) % ny), k = int(g / (std::int64_t(nx) * ny));
    return Eigen::Vector3d(lo.x() + i * h, lo.y() + j * h, lo.z() + k * h);
  };
  std::vector<double> field(std::size_t(nx) * ny * nz);
  for (std::int64_t g = 0; g < std::int64_t(field.size()); ++g) {
    const double f = bodyField(pos(g));
    field[g] = f == 0.0 ? 1e-12 : f;  // no grid value exactly on the surface
  }

  std::unordered_map<std::int64_t, int> edgeVertex;
  std::vector<Eigen::Vector3d> verts;
  std::vector<Eigen::Vector3i> tris;
  const std::int64_t n = std::int64_t(field.size());
  auto vertexOn = [&](std::int64_t a, std::int64_t b) {
    if (a > b) std::swap(a, b);
    auto [it, fresh] = edgeVertex.try_emplace(a * n + b, int(verts.size()));
    if (fresh) {
      // Clamped away from the grid points so no two edges share a vertex position.
      const double t = std::clamp(field[a] / (field[a] - field[b]), 0.02, 0.98);
      verts.push_back(pos(a) + t * (pos(b) - pos(a)));
    }
    return it->second;
  };
  auto emit = [&](int a, int b, int c, const Eigen::Vector3d& outward) {
    const Eigen::Vector3d nrm = (verts[b] - verts[a]).cross(verts[c] - verts[a]);
    if (nrm.dot(outward) < 0) std::swap(b, c);
    tris.emplace_back(a, b, c);
  };
  static const int kTets[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7},
                                  {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) {
        std::int64_t c[8];
        int inside = 0;
        for (int q = 0; q < 8; ++q) {
          c[q] = id(i + (q & 1), j + ((q >> 1) & 1), k + ((q >> 2) & 1));
          inside += field[c[q]] < 0;
        }
        if (inside == 0 || inside == 8) continue;
        for (const auto& tet : kTets) {
          std::int64_t in[4], out[4];
          int ni = 0, no = 0;
          for (int q : tet) (field[c[q]] < 0 ? in[ni++] : out[no++]) = c[q];
          if (ni == 0 || no == 0) continue;
          Eigen::Vector3d outward = Eigen::Vector3d::Zero();
          for (int q = 0; q < no; ++q) outward += pos(out[q]) / no;
          for (int q = 0; q < ni; ++q) outward -= pos(in[q]) / ni;
          if (ni == 1 || no == 1) {
            const std::int64_t apex = ni == 1 ? in[0] : out[0];
            const std::int64_t* rest = ni == 1 ? out : in;
            emit(vertexOn(apex, rest[0]), vertexOn(apex, rest[1]), vertexOn(apex, rest[2]),
                 outward);
          } else {
            const int q0 = vertexOn(in[0], out[0]), q1 = vertexOn(in[0], out[1]);
            const int q2 = vertexOn(in[1], out[1]), q3 = vertexOn(in[1], out[0]);
            emit(q0, q1, q2, outward);
            emit(q0, q2, q3, outward);
          }
        }
      }
  vertices.resize(Eigen::Index(verts.size()), 3);
  for (std::size_t v = 0; v < verts.size(); ++v) vertices.row(Eigen::Index(v)) = verts[v];
  faces.resize(Eigen::Index(tris.size()), 3);
  for (std::size_t f = 0; f < tris.size(); ++f) faces.row(Eigen::Index(f)) = tris[f];
}

}  // namespace procedural
}  // namespace s4d
