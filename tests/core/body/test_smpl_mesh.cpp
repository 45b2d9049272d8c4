// The real SMPL-topology mesh from the SLOPER4D repository: topology counts and validity,
// and the visibility helpers on it.
#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "core/body/visibility.h"
#include "test_support.h"

using namespace s4d;

namespace {

// Minimal reader for this one layout (vertex: double x y z, uchar rgb; face: uchar + 3 uint).
void readSmplPly(const std::filesystem::path& path, VertexMatrix& v, FaceMatrix& f) {
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in) << path;
  std::string line;
  int nv = -1, nf = -1;
  while (std::getline(in, line) && line != "end_header") {
    if (line.rfind("element vertex ", 0) == 0) nv = std::stoi(line.substr(15));
    if (line.rfind("element face ", 0) == 0) nf = std::stoi(line.substr(13));
  }
  ASSERT_GT(nv, 0);
  ASSERT_GT(nf, 0);
  v.resize(nv, 3);
  f.resize(nf, 3);
  for (int i = 0; i < nv; ++i) {
    double xyz[3];
    unsigned char rgb[3];
    in.read(reinterpret_cast<char*>(xyz), 24);
    in.read(reinterpret_cast<char*>(rgb), 3);
    v.row(i) << xyz[0], xyz[1], xyz[2];
  }
  for (int i = 0; i < nf; ++i) {
    unsigned char n;
    std::uint32_t idx[3];
    in.read(reinterpret_cast<char*>(&n), 1);
    ASSERT_EQ(n, 3) << "face " << i;
    in.read(reinterpret_cast<char*>(idx), 12);
    f.row(i) << int(idx[0]), int(idx[1]), int(idx[2]);
  }
  ASSERT_TRUE(in) << "truncated " << path;
  ASSERT_EQ(in.peek(), EOF);
}

}  // namespace

TEST(SmplMesh, RealMeshHasSmplTopologyAndIsClosedAndOutward) {
  VertexMatrix v;
  FaceMatrix f;
  readSmplPly(test::sharedTestData() / "smpl/sloper4d_smpl_sample.ply", v, f);
  ASSERT_EQ(v.rows(), 6890);
  ASSERT_EQ(f.rows(), 13776);
  EXPECT_GE(f.minCoeff(), 0);
  EXPECT_LT(f.maxCoeff(), 6890);
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index k = 0; k < f.rows(); ++k) {
    EXPECT_TRUE(f(k, 0) != f(k, 1) && f(k, 1) != f(k, 2) && f(k, 0) != f(k, 2)) << k;
    for (int e = 0; e < 3; ++e) ++directed[{f(k, e), f(k, (e + 1) % 3)}];
  }
  EXPECT_EQ(directed.size(), 3u * 13776u);
  for (const auto& [edge, count] : directed)
    ASSERT_EQ(directed.count({edge.second, edge.first}), 1u);
  double volume = 0;
  for (Eigen::Index k = 0; k < f.rows(); ++k)
    volume += Eigen::Vector3d(v.row(f(k, 0)))
                  .dot(Eigen::Vector3d(v.row(f(k, 1))).cross(Eigen::Vector3d(v.row(f(k, 2))))) /
              6;
  EXPECT_NEAR(volume, 0.0734, 0.001);  // positive: outward winding
}

TEST(SmplMesh, VisibleSurfaceFromAViewpointIsTheFrontHalf) {
  VertexMatrix v;
  FaceMatrix f;
  readSmplPly(test::sharedTestData() / "smpl/sloper4d_smpl_sample.ply", v, f);
  const Eigen::Vector3d centre = v.colwise().mean().transpose();
  const VertexMatrix n = vertexNormals(v, f);
  for (Eigen::Index i = 0; i < n.rows(); ++i) ASSERT_NEAR(n.row(i).norm(), 1.0, 1e-9);
  for (const Eigen::Vector3d& dir : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, -1, 0.2)}) {
    const Eigen::Vector3d eye = centre + 6.0 * dir.normalized();
    const std::vector<bool> vis = visibleFaces(v, f, eye);
    int visible = 0;
    for (Eigen::Index k = 0; k < f.rows(); ++k) {
      if (!vis[k]) continue;
      ++visible;
      const Eigen::Vector3d a = v.row(f(k, 0)), b = v.row(f(k, 1)), c = v.row(f(k, 2));
      ASSERT_LT((b - a).cross(c - a).dot(a - eye), 0) << "back face marked visible";
    }
    EXPECT_GT(visible, 13776 * 0.25);
    EXPECT_LT(visible, 13776 * 0.55);
    // 0.2 degree rays at 6 m: about 2 cm apart, some hundreds of points on a body.
    const auto samples = sampleVisibleSurface(v, f, eye, {});
    EXPECT_GT(samples.size(), 500u);
    EXPECT_LT(samples.size(), 6000u);
    // The two grids differ, so a grazing face hit by a ray may lose its own z-buffer cell.
    std::size_t onVisible = 0;
    for (const auto& s : samples) {
      onVisible += vis[s.face];
      // The sample lies on the plane of its face.
      const Eigen::Vector3d a = v.row(f(s.face, 0)), b = v.row(f(s.face, 1)),
                            c = v.row(f(s.face, 2));
      ASSERT_LT(std::abs((b - a).cross(c - a).normalized().dot(s.point - a)), 1e-9);
      ASSERT_LT((b - a).cross(c - a).dot(a - eye), 0);
    }
    EXPECT_GT(double(onVisible), 0.97 * double(samples.size()));
    std::printf("view %d: %d visible faces, %zu samples, %zu on visible faces\n", int(dir.y() < 0),
                visible, samples.size(), onVisible);
  }
}
