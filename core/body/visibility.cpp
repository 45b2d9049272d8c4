// Visibility of a mesh from a viewpoint: a ray-cast z-buffer over a spherical grid.
#include "core/body/visibility.h"

#include <cmath>
#include <limits>

#include "core/base/error.h"

namespace s4d {

VertexMatrix vertexNormals(const VertexMatrix& vertices, const FaceMatrix& faces) {
  VertexMatrix n = VertexMatrix::Zero(vertices.rows(), 3);
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const Eigen::RowVector3d a = vertices.row(faces(f, 0)), b = vertices.row(faces(f, 1)),
                             c = vertices.row(faces(f, 2));
    const Eigen::RowVector3d area2 = (b - a).cross(c - a);  // length = twice the area
    for (int k = 0; k < 3; ++k) n.row(faces(f, k)) += area2;
  }
  for (Eigen::Index v = 0; v < n.rows(); ++v) {
    const double len = n.row(v).norm();
    if (len > 0) n.row(v) /= len;
  }
  return n;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kMaxCells = 64u << 20;

// Spherical grid around the direction from the viewpoint to the mesh centroid. Cell (i, j)
// is centred at azimuth (i0 + i) * resAz, elevation (j0 + j) * resEl.
class RayGrid {
 public:
  RayGrid(const VertexMatrix& v, const FaceMatrix& f, const Eigen::Vector3d& eye, double resAz,
          double resEl)
      : v_(v), f_(f), eye_(eye), resAz_(resAz), resEl_(resEl) {
    if (!(resAz > 0) || !(resEl > 0)) throw InvalidArgument("angular resolution must be > 0");
    Eigen::Vector3d centroid = v.colwise().mean().transpose();
    fwd_ = centroid - eye;
    if (fwd_.norm() < 1e-12) fwd_ = Eigen::Vector3d::UnitX();
    fwd_.normalize();
    Eigen::Vector3d ref =
        std::abs(fwd_.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
    up_ = (ref - ref.dot(fwd_) * fwd_).normalized();
    right_ = fwd_.cross(up_);
    double azLo = kInf, azHi = -kInf, elLo = kInf, elHi = -kInf;
    for (Eigen::Index i = 0; i < v.rows(); ++i) {
      const auto [az, el] = angles(v.row(i).transpose());
      azLo = std::min(azLo, az), azHi = std::max(azHi, az);
      elLo = std::min(elLo, el), elHi = std::max(elHi, el);
    }
    i0_ = static_cast<long>(std::floor(azLo / resAz)) - 1;
    j0_ = static_cast<long>(std::floor(elLo / resEl)) - 1;
    ni_ = static_cast<long>(std::ceil(azHi / resAz)) + 2 - i0_;
    nj_ = static_cast<long>(std::ceil(elHi / resEl)) + 2 - j0_;
    if (double(ni_) * double(nj_) > double(kMaxCells))
      throw InvalidArgument("visibility: angular resolution too fine for the mesh's extent");
    depth_.assign(std::size_t(ni_) * nj_, kInf);
    face_.assign(depth_.size(), -1);
    for (Eigen::Index k = 0; k < f.rows(); ++k)
      if (frontFacing(k)) rasterise(k);
  }

  std::pair<double, double> angles(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - eye_;
    const double x = d.dot(right_), y = d.dot(up_), z = d.dot(fwd_);
    return {std::atan2(x, z), std::atan2(y, std::hypot(x, z))};
  }
  Eigen::Vector3d direction(long i, long j) const {
    const double az = double(i0_ + i) * resAz_, el = double(j0_ + j) * resEl_;
    return std::cos(el) * (std::cos(az) * fwd_ + std::sin(az) * right_) + std::sin(el) * up_;
  }
  bool frontFacing(Eigen::Index k) const {
    const Eigen::Vector3d a = v_.row(f_(k, 0)), b = v_.row(f_(k, 1)), c = v_.row(f_(k, 2));
    return (b - a).cross(c - a).dot(a - eye_) < 0;
  }
  // Cell containing the direction to p, or -1 outside the grid.
  long cellOf(const Eigen::Vector3d& p) const {
    const auto [az, el] = angles(p);
    const long i = std::lround(az / resAz_) - i0_, j = std::lround(el / resEl_) - j0_;
    return (i < 0 || j < 0 || i >= ni_ || j >= nj_) ? -1 : j * ni_ + i;
  }
  double depth(long cell) const { return depth_[cell]; }
  int face(long cell) const { return face_[cell]; }
  std::size_t cells() const { return depth_.size(); }
  Eigen::Vector3d hitPoint(long cell) const {
    return eye_ + depth_[cell] * direction(cell % ni_, cell / ni_);
  }
  const Eigen::Vector3d& eye() const { return eye_; }

 private:
  void rasterise(Eigen::Index k) {
    const Eigen::Vector3d a = v_.row(f_(k, 0)), b = v_.row(f_(k, 1)), c = v_.row(f_(k, 2));
    double azLo = kInf, azHi = -kInf, elLo = kInf, elHi = -kInf;
    for (const Eigen::Vector3d* p : {&a, &b, &c}) {
      const auto [az, el] = angles(*p);
      azLo = std::min(azLo, az), azHi = std::max(azHi, az);
      elLo = std::min(elLo, el), elHi = std::max(elHi, el);
    }
    if (azHi - azLo > M_PI) return;  // straddles the seam behind the viewpoint
    const long iLo = std::max(0L, long(std::floor(azLo / resAz_)) - i0_);
    const long iHi = std::min(ni_ - 1, long(std::ceil(azHi / resAz_)) - i0_);
    const long jLo = std::max(0L, long(std::floor(elLo / resEl_)) - j0_);
    const long jHi = std::min(nj_ - 1, long(std::ceil(elHi / resEl_)) - j0_);
    const Eigen::Vector3d e1 = b - a, e2 = c - a, s = eye_ - a;
    for (long j = jLo; j <= jHi; ++j)
      for (long i = iLo; i <= iHi; ++i) {
        // Moller-Trumbore ray/triangle intersection.
        const Eigen::Vector3d d = direction(i, j);
        const Eigen::Vector3d p = d.cross(e2);
        const double det = e1.dot(p);
        if (std::abs(det) < 1e-18) continue;
        const double u = s.dot(p) / det;
        if (u < 0 || u > 1) continue;
        const Eigen::Vector3d q = s.cross(e1);
        const double w = d.dot(q) / det;
        if (w < 0 || u + w > 1) continue;
        const double t = e2.dot(q) / det;
        const long cell = j * ni_ + i;
        if (t > 0 && t < depth_[cell]) depth_[cell] = t, face_[cell] = int(k);
      }
  }

  const VertexMatrix& v_;
  const FaceMatrix& f_;
  Eigen::Vector3d eye_, fwd_, up_, right_;
  double resAz_, resEl_;
  long i0_ = 0, j0_ = 0, ni_ = 0, nj_ = 0;
  std::vector<double> depth_;
  std::vector<int> face_;
};

}  // namespace

std::vector<bool> visibleFaces(const VertexMatrix& vertices, const FaceMatrix& faces,
                               const Eigen::Vector3d& viewpoint, const VisibilityOptions& options) {
  std::vector<bool> visible(faces.rows(), false);
  if (faces.rows() == 0) return visible;
  const RayGrid grid(vertices, faces, viewpoint, options.angularResolution,
                     options.angularResolution);
  for (std::size_t c = 0; c < grid.cells(); ++c)
    if (grid.face(long(c)) >= 0) visible[grid.face(long(c))] = true;
  // Faces that own no cell centre (small, or partly hidden): visible when their centroid or
  // a corner is no farther than the z-buffer there.
  auto passes = [&](const Eigen::Vector3d& p) {
    const long cell = grid.cellOf(p);
    return cell >= 0 && (p - viewpoint).norm() <= grid.depth(cell) + options.depthTolerance;
  };
  for (Eigen::Index k = 0; k < faces.rows(); ++k) {
    if (visible[k] || !grid.frontFacing(k)) continue;
    const Eigen::Vector3d a = vertices.row(faces(k, 0)), b = vertices.row(faces(k, 1)),
                          c = vertices.row(faces(k, 2));
    visible[k] = passes((a + b + c) / 3.0) || passes(a) || passes(b) || passes(c);
  }
  return visible;
}

std::vector<SurfaceSample> sampleVisibleSurface(const VertexMatrix& vertices,
                                                const FaceMatrix& faces,
                                                const Eigen::Vector3d& viewpoint,
                                                const LidarSamplingOptions& options) {
  std::vector<SurfaceSample> out;
  if (faces.rows() == 0) return out;
  const RayGrid grid(vertices, faces, viewpoint, options.azimuthResolution,
                     options.elevationResolution);
  for (std::size_t c = 0; c < grid.cells(); ++c)
    if (grid.face(long(c)) >= 0) out.push_back({grid.hitPoint(long(c)), grid.face(long(c))});
  return out;
}

}  // namespace s4d
