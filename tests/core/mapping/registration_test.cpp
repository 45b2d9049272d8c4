// Registration: known rigid transforms come back (all three methods); the real outdoor scan
// pair gives the same transform from its PCD and its PLY copies, with small residuals.

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "core/base/error.h"
#include "core/mapping/registration.h"
#include "test_support.h"

namespace s4d::mapping {
namespace {

namespace fs = std::filesystem;

fs::path pairDir() {
  return s4d::test::sharedTestData() / "lidar";
}

double rotationAngleDeg(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) {
  const Eigen::Matrix3d r = a.block<3, 3>(0, 0).transpose() * b.block<3, 3>(0, 0);
  return Eigen::AngleAxisd(r).angle() * 180.0 / M_PI;
}

double translationGap(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) {
  return (a.block<3, 1>(0, 3) - b.block<3, 1>(0, 3)).norm();
}

Eigen::Matrix4d knownTransform() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(4.0 * M_PI / 180, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(1.5 * M_PI / 180, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(0.4, -0.25, 0.08);
  return t.matrix();
}

class KnownTransform : public ::testing::TestWithParam<RegistrationMethod> {};

TEST_P(KnownTransform, IsRecoveredFromARigidlyMovedCopy) {
  const PointCloud target = readCloudFile(pairDir() / "scan_pair_fast_gicp" / "251370668.pcd");
  ASSERT_GT(target.size(), 10000u);
  const Eigen::Matrix4d truth = knownTransform();
  // source = truth^-1 * target, so the transform mapping source into target is `truth`.
  PointCloud source;
  const Eigen::Matrix4f inv = truth.inverse().cast<float>();
  for (const auto& p : target.xyz)
    source.xyz.push_back((inv * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.0f)).head<3>());
  RegistrationOptions o;
  o.method = GetParam();
  o.voxelSize = 0.3;
  o.maxIterations = 100;
  const RegistrationResult r = registerClouds(source, target, o);
  const bool ndt = GetParam() == RegistrationMethod::Ndt;
  EXPECT_TRUE(r.converged);
  EXPECT_LT(translationGap(r.transform, truth), ndt ? 0.05 : 0.01);
  EXPECT_LT(rotationAngleDeg(r.transform, truth), ndt ? 0.3 : 0.05);
  EXPECT_GT(r.fitness, 0.95);
  // Source and target are voxelized independently: the residual is a sampling effect of
  // about a third of the voxel.
  EXPECT_LT(r.inlierRmse, 0.12);
}

INSTANTIATE_TEST_SUITE_P(Methods, KnownTransform,
                         ::testing::Values(RegistrationMethod::Gicp, RegistrationMethod::Ndt,
                                           RegistrationMethod::Icp),
                         [](const auto& info) { return registrationMethodName(info.param); });

TEST(Registration, RealScanPairPcdAndPlyCopiesAgree) {
  // fast_gicp's test pair: 251371071 (source) into 251370668 (target); small_gicp's PLY
  // copies hold the same points.
  const PointCloud sourcePcd = readCloudFile(pairDir() / "scan_pair_fast_gicp" / "251371071.pcd");
  const PointCloud targetPcd = readCloudFile(pairDir() / "scan_pair_fast_gicp" / "251370668.pcd");
  const PointCloud sourcePly = readCloudFile(pairDir() / "scan_pair_small_gicp_ply" / "source.ply");
  const PointCloud targetPly = readCloudFile(pairDir() / "scan_pair_small_gicp_ply" / "target.ply");
  ASSERT_EQ(sourcePcd.size(), sourcePly.size());
  ASSERT_EQ(targetPcd.size(), targetPly.size());
  RegistrationOptions o;
  o.voxelSize = 0.25;
  const RegistrationResult a = registerClouds(sourcePcd, targetPcd, o);
  const RegistrationResult b = registerClouds(sourcePly, targetPly, o);
  EXPECT_TRUE(a.converged);
  EXPECT_LT(translationGap(a.transform, b.transform), 1e-4);
  EXPECT_LT(rotationAngleDeg(a.transform, b.transform), 1e-3);
  EXPECT_GT(a.fitness, 0.85);
  EXPECT_LT(a.inlierRmse, o.voxelSize);
  // The scans are about a metre apart: the transform is not the identity.
  EXPECT_GT((a.transform.block<3, 1>(0, 3).norm()), 0.2);
  // NDT and point-to-point ICP land on the same pose as GICP.
  for (RegistrationMethod m : {RegistrationMethod::Ndt, RegistrationMethod::Icp}) {
    RegistrationOptions other = o;
    other.method = m;
    const RegistrationResult c = registerClouds(sourcePcd, targetPcd, other);
    EXPECT_LT(translationGap(a.transform, c.transform), 0.1) << registrationMethodName(m);
    EXPECT_LT(rotationAngleDeg(a.transform, c.transform), 1.0) << registrationMethodName(m);
  }
}

TEST(Registration, BadInputIsRefused) {
  s4d::test::TempDir dir("reg_bad");
  EXPECT_THROW(readCloudFile(dir / "cloud.xyz"), FormatError);
  try {
    readCloudFile(dir / "missing.pcd");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.pcd"), std::string::npos);
  }
  PointCloud tiny;
  tiny.xyz = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0)};
  EXPECT_THROW(registerClouds(tiny, tiny, {}), InvalidArgument);
  RegistrationOptions o;
  o.maxIterations = 0;
  EXPECT_THROW(o.check(), InvalidArgument);
  EXPECT_THROW(parseRegistrationMethod("lm"), InvalidArgument);
}

}  // namespace
}  // namespace s4d::mapping
