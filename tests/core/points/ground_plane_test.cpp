// Ground plane RANSAC on a constructed scene with a known tilted floor, walls and clutter,
// and on a real LiDAR map (hdl_localization map2: a Z-up outdoor map).
#include "core/points/ground_plane.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/base/error.h"
#include "core/pointcloud/pcd.h"
#include "test_support.h"

namespace s4d::points {
namespace {

// Floor z = a x + b y + h (with noise), a tall wall bigger than the floor, boxes above it.
PointCloud tiltedRoom(double a, double b, double h, std::uint32_t seed, std::size_t floorPts,
                      std::vector<bool>* isFloor = nullptr) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-10, 10);
  std::normal_distribution<float> noise(0, 0.01f);
  PointCloud c;
  auto add = [&](float x, float y, float z, bool floor) {
    c.xyz.emplace_back(x, y, z);
    if (isFloor) isFloor->push_back(floor);
  };
  for (std::size_t i = 0; i < floorPts; ++i) {
    const float x = u(rng), y = u(rng);
    add(x, y, static_cast<float>(a * x + b * y + h) + noise(rng), true);
  }
  for (std::size_t i = 0; i < floorPts * 3 / 2; ++i)  // wall x = 10.5, 0..12 m high
    add(10.5f + noise(rng), u(rng), 6 + 0.6f * u(rng), false);
  for (std::size_t i = 0; i < floorPts / 2; ++i) {  // clutter well above the floor
    const float x = 0.3f * u(rng), y = 0.3f * u(rng);
    add(x, y, static_cast<float>(a * x + b * y + h) + 0.5f + 0.1f * std::abs(u(rng)), false);
  }
  c.xyz.emplace_back(std::nanf(""), 0.f, 0.f);  // a NaN point is skipped
  if (isFloor) isFloor->push_back(false);
  return c;
}

TEST(GroundPlane, FindsTheKnownTiltedFloorNotTheBiggerWall) {
  const double a = 0.05, b = -0.03, h = -1.7;
  std::vector<bool> isFloor;
  const PointCloud cloud = tiltedRoom(a, b, h, 1, 20000, &isFloor);
  NullJobContext job;
  const GroundPlane g = fitGroundPlane(cloud, {}, job);
  const Eigen::Vector3d truth = Eigen::Vector3d(-a, -b, 1).normalized();
  EXPECT_LT(std::acos(std::min(1.0, g.normal.dot(truth))) * 180 / M_PI, 0.1);
  EXPECT_NEAR(g.tiltDeg, std::acos(truth.z()) * 180 / M_PI, 0.1);
  // The plane passes through (0, 0, h).
  EXPECT_NEAR(g.signedDistance(Eigen::Vector3d(0, 0, h)), 0, 0.005);
  EXPECT_LT(g.inlierRms, 0.015);
  std::size_t floorInliers = 0;
  for (const auto i : g.inliers) floorInliers += isFloor[i];
  EXPECT_EQ(floorInliers, g.inliers.size());  // no wall or clutter point
  EXPECT_GT(g.inliers.size(), 19000u);        // 5 sigma band keeps almost all floor points
  // R_WL levels the floor: rotated normal is +Z, floor points end at z = height.
  EXPECT_TRUE((g.rotation * g.normal).isApprox(Eigen::Vector3d::UnitZ(), 1e-9));
  EXPECT_NEAR(g.rotation.determinant(), 1, 1e-12);
  const Eigen::Isometry3d level = g.levelingTransform();
  for (const auto i : {g.inliers[0], g.inliers[100], g.inliers[5000]}) {
    EXPECT_NEAR((g.rotation * cloud.xyz[i].cast<double>()).z(), g.height, 0.05);
    EXPECT_NEAR((level * cloud.xyz[i].cast<double>()).z(), 0, 0.05);
  }
  EXPECT_NEAR(g.height, h * truth.z(), 0.01);
}

TEST(GroundPlane, RegionAroundAPickedPoint) {
  // Two floors at different heights: the pick decides.
  PointCloud c;
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(0, 8);
  for (int i = 0; i < 5000; ++i) c.xyz.emplace_back(u(rng), u(rng), 0.0f);
  for (int i = 0; i < 8000; ++i) c.xyz.emplace_back(20 + u(rng), u(rng), 1.2f);
  GroundPlaneOptions o;
  NullJobContext job;
  EXPECT_NEAR(fitGroundPlane(c, o, job).height, 1.2, 1e-4);  // the bigger one
  o.center = Eigen::Vector3d(4, 4, 0);
  o.radius = 6;
  const GroundPlane g = fitGroundPlane(c, o, job);
  EXPECT_NEAR(g.height, 0.0, 1e-4);
  EXPECT_EQ(g.inliers.size(), 5000u);
  for (const auto i : g.inliers) EXPECT_LT(i, 5000u);
}

TEST(GroundPlane, RealMapNormalIsNearlyVertical) {
  const auto map = readPcd(test::sharedTestData() / "lidar/map/hdl_localization_map2.pcd");
  ASSERT_GT(map.cloud.size(), 100000u);
  NullJobContext job;
  GroundPlaneOptions o;
  o.distanceThreshold = 0.1;
  const GroundPlane g = fitGroundPlane(map.cloud, o, job);
  std::printf(
      "map2: %zu points, %zu inliers, normal (%.4f %.4f %.4f), tilt %.3f deg, height %.3f m, rms "
      "%.3f m\n",
      map.cloud.size(), g.inliers.size(), g.normal.x(), g.normal.y(), g.normal.z(), g.tiltDeg,
      g.height, g.inlierRms);
  EXPECT_LT(g.tiltDeg, 3.0);  // the map is Z-up
  EXPECT_GT(g.inliers.size(), map.cloud.size() / 10);
  EXPECT_LT(g.inlierRms, o.distanceThreshold);
  // Most of the map lies above its ground (the ground is the low side of the cloud).
  std::size_t above = 0;
  for (const auto& p : map.cloud.xyz) above += g.signedDistance(p.cast<double>()) > -0.3;
  EXPECT_GT(above, map.cloud.size() * 85 / 100);  // 89% measured: the ground is not all flat
}

TEST(GroundPlane, RotationToZUpIsTheSmallestRotation) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.1, -0.2, 1).normalized();
  const Eigen::Matrix3d r = rotationToZUp(n);
  EXPECT_TRUE((r * n).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  // Its axis is horizontal (no spin about Z): the axis is perpendicular to both.
  const Eigen::AngleAxisd aa(r);
  EXPECT_NEAR(aa.axis().z(), 0, 1e-9);
  EXPECT_NEAR(aa.angle(), std::acos(n.z()), 1e-12);
  EXPECT_TRUE(rotationToZUp(Eigen::Vector3d::UnitZ()).isIdentity(1e-12));
}

TEST(GroundPlane, BadInputIsRefused) {
  NullJobContext job;
  PointCloud two;
  two.xyz = {{0, 0, 0}, {1, 0, 0}, {std::nanf(""), 0, 0}};
  EXPECT_THROW(fitGroundPlane(two, {}, job), InvalidArgument);
  EXPECT_THROW(fitGroundPlane(PointCloud{}, {}, job), InvalidArgument);
  GroundPlaneOptions o;
  o.distanceThreshold = 0;
  EXPECT_THROW(fitGroundPlane(tiltedRoom(0, 0, 0, 3, 500), o, job), InvalidArgument);
  o = {};
  o.center = Eigen::Vector3d(std::nan(""), 0, 0);
  EXPECT_THROW(fitGroundPlane(tiltedRoom(0, 0, 0, 3, 500), o, job), InvalidArgument);
  o = {};
  o.center = Eigen::Vector3d(500, 500, 0);  // no points near
  EXPECT_THROW(fitGroundPlane(tiltedRoom(0, 0, 0, 3, 500), o, job), InvalidArgument);
  // Only a vertical wall: no horizontal plane to find.
  PointCloud wall;
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0, 5);
  for (int i = 0; i < 2000; ++i) wall.xyz.emplace_back(1.0f, u(rng), u(rng));
  EXPECT_THROW(fitGroundPlane(wall, {}, job), Error);
  CancellableJobContext cancelled;
  cancelled.cancel();
  EXPECT_THROW(fitGroundPlane(tiltedRoom(0, 0, 0, 3, 500), {}, cancelled), Cancelled);
}

}  // namespace
}  // namespace s4d::points
