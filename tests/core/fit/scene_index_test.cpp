#include <gtest/gtest.h>

#include "core/fit/fit_input.h"
#include "core/fit/scene_index.h"

namespace s4d::fit {
namespace {

// A 4 m x 4 m floor at z = 0.3 sampled every 5 cm.
std::vector<Eigen::Vector3f> floorPoints() {
  std::vector<Eigen::Vector3f> pts;
  for (int x = 0; x <= 80; ++x)
    for (int y = 0; y <= 80; ++y) pts.emplace_back(-2.f + 0.05f * x, -2.f + 0.05f * y, 0.3f);
  return pts;
}

TEST(SceneIndex, NearestPointAndRadius) {
  const SceneIndex idx(floorPoints());
  const auto i = idx.nearest({0.51, 0.49, 0.4}, 0.3);
  ASSERT_GE(i, 0);
  EXPECT_NEAR(idx.points()[i].x(), 0.5, 1e-6);
  EXPECT_NEAR(idx.points()[i].y(), 0.5, 1e-6);
  EXPECT_EQ(idx.nearest({0, 0, 1.5}, 0.3), -1);  // 1.2 m above: beyond the radius
}

TEST(SceneIndex, LocalPlaneOfAFloor) {
  const SceneIndex idx(floorPoints());
  const auto plane = idx.localPlane({0.2, -0.3, 0.42}, 0.3);
  ASSERT_TRUE(plane);
  EXPECT_NEAR(plane->normal.z(), 1.0, 1e-9);
  EXPECT_NEAR(plane->signedDistance({0.2, -0.3, 0.42}), 0.12, 1e-6);
  EXPECT_NEAR(plane->signedDistance({0.2, -0.3, 0.25}), -0.05, 1e-6);
  EXPECT_FALSE(idx.localPlane({5, 5, 0.3}, 0.3));
  EXPECT_FALSE(idx.localPlane({std::nan(""), 0, 0}, 0.3));
}

TEST(SceneIndex, PointsNearTrajectory) {
  const auto kept = scenePointsNear(floorPoints(), {{0, 0, 1}}, 0.5);
  ASSERT_FALSE(kept.empty());
  for (const auto& p : kept) EXPECT_LE(std::hypot(p.x(), p.y()), 0.5 + 1e-6);
  // A disc of radius 0.5 m at 5 cm spacing holds about pi * 10^2 points.
  EXPECT_NEAR(static_cast<double>(kept.size()), 314, 20);
}

}  // namespace
}  // namespace s4d::fit
