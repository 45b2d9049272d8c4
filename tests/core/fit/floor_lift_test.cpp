#include <gtest/gtest.h>

#include <cmath>

#include "core/fit/floor_lift.h"
#include "core/fit/scene_index.h"

namespace s4d::fit {
namespace {

// A floor at z = 0 sampled every 5 cm, each point 2 mm up or down in a checkerboard (the
// noise of a scanned floor, zero on average), and a tread 18 cm up for x >= 1.
std::vector<Eigen::Vector3f> noisyFloorWithStep() {
  std::vector<Eigen::Vector3f> pts;
  for (int x = -40; x <= 40; ++x)
    for (int y = -40; y <= 40; ++y) {
      const float noise = ((x + y) % 2 == 0) ? 0.002f : -0.002f;
      const float z = (x >= 20 ? 0.18f : 0.0f) + noise;
      pts.emplace_back(0.05f * x, 0.05f * y, z);
    }
  return pts;
}

TEST(SceneIndexLevelPlane, AveragesTheLevelsNoiseAndLeavesTheOtherTreadOut) {
  const SceneIndex idx(noisyFloorWithStep());
  // Nearest point (0, 0) is 2 mm up; the level's mean is the true floor.
  const auto plane = idx.levelPlane({0.0, 0.0, 0.05}, 0.3, 0.03);
  ASSERT_TRUE(plane);
  EXPECT_NEAR(plane->signedDistance({0.0, 0.0, 0.0}), 0.0, 5e-4);
  EXPECT_GT(plane->normal.z(), 0.999);
  // Beside the step (its edge 4 cm away): the upper tread is not averaged in.
  const auto lower = idx.levelPlane({0.91, 0.0, 0.0}, 0.3, 0.03);
  ASSERT_TRUE(lower);
  EXPECT_NEAR(lower->signedDistance({0.91, 0.0, 0.0}), 0.0, 1e-3);
  EXPECT_GT(lower->normal.z(), 0.999);
  // The plane through the nearest point reads that point's noise.
  const auto local = idx.localPlane({0.0, 0.0, 0.05}, 0.3);
  ASSERT_TRUE(local);
  EXPECT_NEAR(local->signedDistance({0.0, 0.0, 0.0}), -0.002, 5e-4);
  EXPECT_FALSE(idx.levelPlane({9, 9, 0}, 0.3, 0.03));
}

TEST(FloorLift, SunkDepthIsTheDeepestVertexUnderTheLevelFloor) {
  const SceneIndex idx(noisyFloorWithStep());
  // Three sole vertices, the deepest 8 mm under the floor.
  EXPECT_NEAR(sunkDepth(idx, {{0.0, 0.0, -0.008}, {0.1, 0.0, -0.003}, {0.2, 0.1, 0.01}}), 0.008,
              1e-3);
  // Above the floor: no lift.
  EXPECT_EQ(sunkDepth(idx, {{0.0, 0.0, 0.004}, {0.1, 0.0, 0.02}}), 0.0);
  // Deeper than the band (5 cm): under another level's plane, not this floor's.
  EXPECT_EQ(sunkDepth(idx, {{0.0, 0.0, -0.08}}), 0.0);
  // On the lower tread beside the step: the depth is to the lower tread.
  EXPECT_NEAR(sunkDepth(idx, {{0.9, 0.0, -0.004}}), 0.004, 1e-3);
  // Nothing near: no lift.
  EXPECT_EQ(sunkDepth(idx, {{9.0, 9.0, -0.01}}), 0.0);
  EXPECT_EQ(sunkDepth(idx, {}), 0.0);
}

TEST(FloorLift, SunkDepthIgnoresWalls) {
  // A wall in the plane x = 0 (points in y and z): its normal is horizontal.
  std::vector<Eigen::Vector3f> wall;
  for (int y = -20; y <= 20; ++y)
    for (int z = 0; z <= 40; ++z) wall.emplace_back(0.f, 0.05f * y, 0.05f * z);
  const SceneIndex idx(wall);
  EXPECT_EQ(sunkDepth(idx, {{-0.01, 0.0, 0.5}, {0.01, 0.0, 0.5}}), 0.0);
}

TEST(FloorLift, SmoothLiftNeverFallsBelowADepthAndKeepsConstants) {
  const std::vector<double> depths = {0, 0, 0, 0.006, 0, 0, 0.002, 0.002, 0, 0, 0, 0};
  for (int w : {0, 1, 2, 3}) {
    const std::vector<double> lift = smoothLift(depths, w);
    ASSERT_EQ(lift.size(), depths.size());
    for (std::size_t i = 0; i < depths.size(); ++i) EXPECT_GE(lift[i], depths[i] - 1e-15) << w;
  }
  EXPECT_EQ(smoothLift(depths, 0), depths);
  // A lone spike becomes a ramp: with w = 1 frame 3's neighbours carry part of it.
  const std::vector<double> one = smoothLift(depths, 1);
  EXPECT_NEAR(one[3], 0.006, 1e-12);
  EXPECT_NEAR(one[1], 0.002, 1e-12);  // the mean of the widened 0, 0, 0.006
  EXPECT_NEAR(one[0], 0.0, 1e-12);
  const std::vector<double> flat(7, 0.004);
  for (double v : smoothLift(flat, 2)) EXPECT_NEAR(v, 0.004, 1e-15);
  EXPECT_TRUE(smoothLift({}, 2).empty());
}

}  // namespace
}  // namespace s4d::fit
