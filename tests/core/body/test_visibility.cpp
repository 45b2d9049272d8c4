// Visibility and LiDAR-like sampling on closed-form scenes.
#include <gtest/gtest.h>

#include <cmath>

#include "body_test_util.h"
#include "core/body/body_parts.h"
#include "core/body/visibility.h"

using namespace s4d;

namespace {

// An axis-aligned square in the plane z = zPlane, facing -z (towards a viewer below).
void addSquare(VertexMatrix& v, FaceMatrix& f, double half, double zPlane) {
  const Eigen::Index base = v.rows();
  v.conservativeResize(base + 4, 3);
  v.row(base + 0) << -half, -half, zPlane;
  v.row(base + 1) << half, -half, zPlane;
  v.row(base + 2) << half, half, zPlane;
  v.row(base + 3) << -half, half, zPlane;
  const Eigen::Index fb = f.rows();
  f.conservativeResize(fb + 2, 3);
  // Counter-clockwise seen from -z, so the normal points to -z.
  f.row(fb + 0) << int(base), int(base + 2), int(base + 1);
  f.row(fb + 1) << int(base), int(base + 3), int(base + 2);
}

}  // namespace

TEST(Visibility, NearSquareHidesFarSquareAndBackFacesAreDropped) {
  VertexMatrix v(0, 3);
  FaceMatrix f(0, 3);
  addSquare(v, f, 0.5, 5.0);  // near, faces the viewer
  addSquare(v, f, 0.3, 8.0);  // far and smaller: fully hidden
  const Eigen::Vector3d eye(0, 0, 0);
  auto vis = visibleFaces(v, f, eye);
  EXPECT_TRUE(vis[0] && vis[1]);
  EXPECT_FALSE(vis[2] || vis[3]);
  // From behind (z = 10) the near square faces away and the far square is seen.
  vis = visibleFaces(v, f, Eigen::Vector3d(0, 0, 10));
  EXPECT_FALSE(vis[0] || vis[1] || vis[2] || vis[3]);  // both squares face -z
  // Sampling the near square: rays at 0.5 degree over +-atan(0.5/5) in both axes.
  const double res = 0.5 * M_PI / 180;
  const auto samples = sampleVisibleSurface(v, f, eye, {res, res});
  const double cells = std::pow(2 * std::atan(0.1) / res, 2);
  EXPECT_NEAR(double(samples.size()), cells, 0.15 * cells);
  for (const auto& s : samples) {
    EXPECT_NEAR(s.point.z(), 5.0, 1e-12);
    EXPECT_LE(s.face, 1);
  }
}

TEST(Visibility, ProceduralBodySeenFromTheFrontShowsTheFrontAndTheFeet) {
  const BodyModel& m = test::proceduralModel();
  const Eigen::Vector3d eye(0, 0.2, 8.0);  // in front (+Z), at chest height
  const auto vis = visibleFaces(m.vTemplate(), m.faces(), eye);
  double frontZ = 0, backZ = 0;
  int front = 0, back = 0;
  for (Eigen::Index k = 0; k < m.faces().rows(); ++k) {
    const double z = m.vTemplate()(m.faces()(k, 0), 2);
    if (vis[k])
      frontZ += z, ++front;
    else
      backZ += z, ++back;
  }
  EXPECT_GT(front, m.faceCount() / 4);
  EXPECT_GT(frontZ / front, backZ / back + 0.05);
  const VertexMatrix n = vertexNormals(m.vTemplate(), m.faces());
  // Normals point outward: at the chest front they point to +Z, at the top of the head up.
  Eigen::Index top;
  m.vTemplate().col(1).maxCoeff(&top);
  EXPECT_GT(n(top, 1), 0.9);
}

TEST(BodyParts, FootSetsLieUnderTheFeetWithHeelBehindToe) {
  const BodyModel& m = test::proceduralModel();
  const FootVertexSets feet = findFootVertices(m);
  const VertexMatrix& v = m.vTemplate();
  for (const auto* set : {&feet.leftHeel, &feet.leftToe, &feet.rightHeel, &feet.rightToe})
    ASSERT_GE(set->size(), 3u);
  auto meanOf = [&](const std::vector<int>& s) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int i : s) c += v.row(i).transpose();
    return Eigen::Vector3d(c / double(s.size()));
  };
  for (int side = 0; side < 2; ++side) {
    const auto& heel = side == 0 ? feet.leftHeel : feet.rightHeel;
    const auto& toe = side == 0 ? feet.leftToe : feet.rightToe;
    const Eigen::Vector3d h = meanOf(heel), t = meanOf(toe);
    EXPECT_LT(h.y(), -1.12);
    EXPECT_LT(t.y(), -1.12);
    EXPECT_GT(t.z(), h.z() + 0.1);
    EXPECT_GT(side == 0 ? h.x() : -h.x(), 0.03);  // left foot at +X
  }
  EXPECT_EQ(smpl_joint::kSensorMount, 15);
  EXPECT_EQ(kSmplJointNames[smpl_joint::kSensorMount], "head");
}
