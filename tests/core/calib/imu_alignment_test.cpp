// IMU to world in XY: a path turned by a known yaw and shifted is brought back.
#include "core/calib/imu_alignment.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/base/error.h"

namespace s4d::calib {
namespace {

std::vector<Eigen::Vector3d> walk(int n) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) {
    const double t = 0.05 * i;
    p.emplace_back(3 * std::sin(0.4 * t) + 0.5 * t, 2 * std::cos(0.3 * t),
                   0.9 + 0.02 * std::sin(t));
  }
  return p;
}

TEST(ImuAlignment, RecoversKnownYawAndTranslation) {
  const auto world = walk(400);
  const double yaw = 37.0 * M_PI / 180.0;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d t(12.5, -3.25, 0.4);
  // imu = R^T (world - t): world = R imu + t.
  std::vector<Eigen::Vector3d> imu;
  for (const auto& p : world) imu.push_back(r.transpose() * (p - t));
  const ImuAlignment a = alignImuToWorld(imu, world);
  EXPECT_NEAR(a.yawRad, yaw, 1e-9);
  EXPECT_NEAR((a.translation - t).norm(), 0, 1e-9);
  EXPECT_TRUE(a.rotation.isApprox(r, 1e-9));
  EXPECT_LT(a.rmsErrorXY, 1e-9);
  EXPECT_NEAR((a.apply(imu[123]) - world[123]).norm(), 0, 1e-9);
}

TEST(ImuAlignment, NoisyAndLargeYaw) {
  const auto world = walk(600);
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0, 0.03);
  for (const double deg : {-170.0, -90.0, 5.0, 135.0, 179.0}) {
    const double yaw = deg * M_PI / 180.0;
    const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    std::vector<Eigen::Vector3d> imu;
    for (const auto& p : world)
      imu.push_back(r.transpose() * (p - Eigen::Vector3d(1, 2, 0)) +
                    Eigen::Vector3d(n(rng), n(rng), n(rng)));
    const ImuAlignment a = alignImuToWorld(imu, world);
    const double d = std::remainder(a.yawRad - yaw, 2 * M_PI);
    EXPECT_LT(std::abs(d) * 180 / M_PI, 0.5) << deg;
    EXPECT_NEAR(a.rmsErrorXY, 0.03 * std::sqrt(2.0), 0.01) << deg;
  }
}

TEST(ImuAlignment, MirroredPathStillGivesARotation) {
  // A mirror image cannot be matched by a rotation: the result must still be one.
  const auto world = walk(200);
  std::vector<Eigen::Vector3d> imu;
  for (const auto& p : world) imu.emplace_back(p.x(), -p.y(), p.z());
  const ImuAlignment a = alignImuToWorld(imu, world);
  EXPECT_NEAR(a.rotation.determinant(), 1.0, 1e-12);
  EXPECT_GT(a.rmsErrorXY, 0.1);
}

TEST(ImuAlignment, BadInputIsRefused) {
  const auto world = walk(50);
  EXPECT_THROW(alignImuToWorld(world, walk(49)), InvalidArgument);
  EXPECT_THROW(alignImuToWorld(walk(2), walk(2)), InvalidArgument);
  auto nan = world;
  nan[7].x() = std::nan("");
  EXPECT_THROW(alignImuToWorld(nan, world), InvalidArgument);
  // Standing still: heading unobservable.
  std::vector<Eigen::Vector3d> still(50, Eigen::Vector3d(1, 1, 1));
  EXPECT_THROW(alignImuToWorld(still, still), InvalidArgument);
}

}  // namespace
}  // namespace s4d::calib
