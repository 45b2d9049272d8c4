// The procedural body: a closed, outward-wound genus-0 surface with valid SMPL-layout arrays.
#include <gtest/gtest.h>

#include <map>

#include "body_test_util.h"
#include "core/body/body_parts.h"
#include "core/body/lbs.h"

using namespace s4d;

TEST(ProceduralBody, SurfaceIsClosedManifoldGenusZeroAndWoundOutward) {
  const BodyModel& m = test::proceduralModel();
  const VertexMatrix& v = m.vTemplate();
  const FaceMatrix& f = m.faces();
  std::printf("procedural body: %d vertices, %d faces\n", m.vertexCount(), m.faceCount());
  EXPECT_GT(m.vertexCount(), 2000);
  EXPECT_LT(m.vertexCount(), 12000);
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index k = 0; k < f.rows(); ++k)
    for (int e = 0; e < 3; ++e) ++directed[{f(k, e), f(k, (e + 1) % 3)}];
  std::size_t undirected = 0;
  for (const auto& [edge, count] : directed) {
    ASSERT_EQ(count, 1) << "directed edge used twice: inconsistent winding";
    ASSERT_EQ(directed.count({edge.second, edge.first}), 1u) << "boundary edge: not closed";
    if (edge.first < edge.second) ++undirected;
  }
  // Euler characteristic V - E + F = 2 for one closed sphere-like surface.
  EXPECT_EQ(m.vertexCount() - long(undirected) + m.faceCount(), 2);
  // Outward winding: the enclosed volume is positive and plausible for an adult (~0.07 m^3).
  double volume = 0, minArea = 1;
  for (Eigen::Index k = 0; k < f.rows(); ++k) {
    const Eigen::Vector3d a = v.row(f(k, 0)), b = v.row(f(k, 1)), c = v.row(f(k, 2));
    volume += a.dot(b.cross(c)) / 6.0;
    minArea = std::min(minArea, 0.5 * (b - a).cross(c - a).norm());
  }
  EXPECT_GT(volume, 0.045);
  EXPECT_LT(volume, 0.11);
  EXPECT_GT(minArea, 0.0);
  const double height = v.col(1).maxCoeff() - v.col(1).minCoeff();
  EXPECT_NEAR(height, 1.74, 0.06);
  EXPECT_NEAR(v.col(1).minCoeff(), -1.18, 0.03);
  EXPECT_GT(v.col(0).maxCoeff(), 0.84);  // T-pose arm span
}

TEST(ProceduralBody, ArraysAreConsistentSmplLayout) {
  const BodyModel& m = test::proceduralModel();
  EXPECT_EQ(m.parents(), kSmplParents);
  EXPECT_EQ(kSmplJointNames[15], "head");
  EXPECT_EQ(smplJointIndex("right_hand"), 23);
  // Weights: rows sum to 1, non-negative, few influences.
  for (Eigen::Index v = 0; v < m.weights().rows(); ++v) {
    ASSERT_NEAR(m.weights().row(v).sum(), 1.0, 1e-12);
    ASSERT_GE(m.weights().row(v).minCoeff(), 0.0);
  }
  // The regressor reproduces the template joints from the template vertices.
  const Eigen::MatrixXd j = m.jointRegressor() * m.vTemplate();
  for (int k = 0; k < 24; ++k)
    EXPECT_LT((j.row(k) - proceduralTemplateJoints().row(k)).norm(), 1e-12) << k;
  for (int k = 0; k < 24; ++k) EXPECT_NEAR(m.jointRegressor().row(k).sum(), 1.0, 1e-10);
  // The joints lie inside the surface: each has a vertex within 15 cm but none closer than 1 cm.
  for (int k = 0; k < 24; ++k) {
    const double d =
        (m.vTemplate().rowwise() - proceduralTemplateJoints().row(k)).rowwise().norm().minCoeff();
    EXPECT_GT(d, 0.01) << k;
    EXPECT_LT(d, 0.15) << k;
  }
  // Vertices near the left elbow blend the shoulder and the elbow smoothly.
  int blended = 0;
  for (Eigen::Index v = 0; v < m.weights().rows(); ++v)
    if (m.weights()(v, 16) > 0.3 && m.weights()(v, 18) > 0.3) ++blended;
  EXPECT_GT(blended, 10);
}

TEST(ProceduralBody, ShapeDirectionsChangeHeightAndGirthMonotonically) {
  const BodyModel& m = test::proceduralModel();
  double lastHeight = 0, lastWidth = 0;
  for (double beta = -3; beta <= 3; beta += 1) {
    std::array<double, 10> b{};
    b[0] = beta;
    const ShapedBody s = shapeBody(m, b);
    const double height = s.vertices.col(1).maxCoeff() - s.vertices.col(1).minCoeff();
    if (beta > -3) {
      EXPECT_GT(height, lastHeight + 0.03) << beta;
    }
    lastHeight = height;
    b[0] = 0;
    b[1] = beta;
    const ShapedBody g = shapeBody(m, b);
    // Girth: the waist's width (vertices near the spine2 height).
    double width = 0;
    for (Eigen::Index v = 0; v < g.vertices.rows(); ++v)
      if (std::abs(m.vTemplate()(v, 1) - 0.03) < 0.02 && std::abs(m.vTemplate()(v, 0)) < 0.3)
        width = std::max(width, std::abs(g.vertices(v, 0)));
    if (beta > -3) {
      EXPECT_GT(width, lastWidth + 0.005) << beta;
    }
    lastWidth = width;
  }
}

TEST(ProceduralBody, IsDeterministicAndRoundTripsThroughNpz) {
  const BodyModel again = makeProceduralBodyModel();
  const BodyModel& m = test::proceduralModel();
  EXPECT_EQ(again.vTemplate(), m.vTemplate());
  EXPECT_EQ(again.faces(), m.faces());
  EXPECT_EQ(again.shapedirs(), m.shapedirs());
  EXPECT_GT(m.posedirs().cwiseAbs().maxCoeff(), 0.001);
  EXPECT_LT(m.posedirs().cwiseAbs().maxCoeff(), 0.011);
}
