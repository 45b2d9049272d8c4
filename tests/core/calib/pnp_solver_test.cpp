// PnP extrinsics against closed-form cases: points projected through a known pose and the
// distortion model, with noise and gross outliers; degenerate input is refused.
#include "core/calib/pnp_solver.h"

#include <cmath>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "test_support.h"

namespace s4d::calib {
namespace {

CameraIntrinsics hdCamera() {
  CameraIntrinsics k;
  k.width = 1920;
  k.height = 1080;
  k.fx = 600;
  k.fy = 599.8;
  k.cx = 971.5;
  k.cy = 535.7;
  k.dist = {-0.06, 0.008, 0.0004, -0.0003, 0.0};
  return k;
}

Eigen::Isometry3d makePose(double rx, double ry, double rz, Eigen::Vector3d t) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  p.translation() = t;
  return p;
}

struct Scene {
  Eigen::Isometry3d lidarToWorld, lidarToCamera, worldToCamera;
};

Scene makeScene() {
  Scene s;
  s.lidarToWorld = makePose(0.05, -0.1, 1.2, {4.0, -2.0, 1.6});
  s.lidarToCamera = makePose(-1.6, 0.02, -1.5, {0.05, -0.1, 0.08});
  s.worldToCamera = s.lidarToCamera * s.lidarToWorld.inverse();
  return s;
}

// n picks of world points in front of the camera, seen inside the image, with pixel noise.
std::vector<Correspondence> makePairs(const Scene& s, const CameraIntrinsics& k, int n,
                                      double noisePx, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1), depth(3, 25);
  std::normal_distribution<double> noise(0, 1);
  const Eigen::Isometry3d camToWorld = s.worldToCamera.inverse();
  std::vector<Correspondence> out;
  while (static_cast<int>(out.size()) < n) {
    const double z = depth(rng);
    const Eigen::Vector3d pc(u(rng) * 1.4 * z, u(rng) * 0.8 * z, z);
    const Eigen::Vector3d pw = camToWorld * pc;
    const auto px = projectWorldPoint(k, s.worldToCamera, pw);
    if (!px || px->x() < 0 || px->y() < 0 || px->x() >= k.width || px->y() >= k.height) continue;
    out.push_back({*px + noisePx * Eigen::Vector2d(noise(rng), noise(rng)), pw});
  }
  return out;
}

TEST(PnpSolver, ExactPairsRecoverThePose) {
  const Scene s = makeScene();
  std::mt19937 rng(3);
  const auto pairs = makePairs(s, hdCamera(), 12, 0.0, rng);
  const PnpResult r = solveLidarToCamera(pairs, hdCamera(), s.lidarToWorld);
  EXPECT_LT(rotationErrorDeg(r.lidarToCamera, s.lidarToCamera), 1e-5);
  EXPECT_LT(translationError(r.lidarToCamera, s.lidarToCamera), 1e-5);
  EXPECT_LT(rotationErrorDeg(r.worldToCamera, s.worldToCamera), 1e-5);
  // cam_pose = lidar2cam * world2lidar
  EXPECT_TRUE(r.worldToCamera.matrix().isApprox(
      (r.lidarToCamera * s.lidarToWorld.inverse()).matrix(), 1e-9));
  EXPECT_EQ(r.inlierCount, 12);
  ASSERT_EQ(r.residuals.size(), 12u);
  for (const auto& res : r.residuals) {
    EXPECT_LT(res.errorPx, 1e-4);
    EXPECT_FALSE(res.outlier);
  }
}

TEST(PnpSolver, NoisyPairsWithOutliersAreFlagged) {
  const Scene s = makeScene();
  double worstRot = 0, worstTrans = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    std::mt19937 rng(seed);
    auto pairs = makePairs(s, hdCamera(), 14, 1.0, rng);
    pairs[2].pixel += Eigen::Vector2d(60, -35);  // two wrong picks
    pairs[9].pixel += Eigen::Vector2d(-25, 80);
    const PnpResult r = solveLidarToCamera(pairs, hdCamera(), s.lidarToWorld);
    EXPECT_TRUE(r.residuals[2].outlier) << seed;
    EXPECT_TRUE(r.residuals[9].outlier) << seed;
    EXPECT_GT(r.residuals[2].errorPx, 30) << seed;
    EXPECT_EQ(r.inlierCount, 12) << seed;
    EXPECT_LT(r.inlierRmsPx, 2.5) << seed;
    worstRot = std::max(worstRot, rotationErrorDeg(r.lidarToCamera, s.lidarToCamera));
    worstTrans = std::max(worstTrans, translationError(r.lidarToCamera, s.lidarToCamera));
  }
  std::printf(
      "closed-form, 12 inliers + 2 outliers, 1 px noise, 10 seeds: worst %.3f deg, %.3f m\n",
      worstRot, worstTrans);
  EXPECT_LT(worstRot, 0.3);
  EXPECT_LT(worstTrans, 0.05);
}

TEST(PnpSolver, WithoutRansacAllPairsEnterTheSolve) {
  const Scene s = makeScene();
  std::mt19937 rng(7);
  const auto pairs = makePairs(s, hdCamera(), 8, 0.0, rng);
  PnpOptions o;
  o.useRansac = false;
  const PnpResult r = solveLidarToCamera(pairs, hdCamera(), s.lidarToWorld, o);
  EXPECT_LT(rotationErrorDeg(r.lidarToCamera, s.lidarToCamera), 1e-5);
}

TEST(PnpSolver, DegenerateInputIsRefused) {
  const Scene s = makeScene();
  const CameraIntrinsics k = hdCamera();
  std::mt19937 rng(5);
  auto pairs = makePairs(s, k, 12, 0.0, rng);
  // Too few pairs.
  std::vector<Correspondence> five(pairs.begin(), pairs.begin() + 5);
  EXPECT_THROW(solveLidarToCamera(five, k, s.lidarToWorld), DegenerateInput);
  // NaN.
  auto withNan = pairs;
  withNan[4].world.y() = std::nan("");
  try {
    solveLidarToCamera(withNan, k, s.lidarToWorld);
    FAIL();
  } catch (const DegenerateInput& e) {
    EXPECT_NE(std::string(e.what()).find("pair 5"), std::string::npos) << e.what();
  }
  // Collinear world points (on one line through the scene).
  std::vector<Correspondence> line;
  const Eigen::Isometry3d camToWorld = s.worldToCamera.inverse();
  for (int i = 0; i < 10; ++i) {
    const Eigen::Vector3d pw = camToWorld * Eigen::Vector3d(-2 + 0.4 * i, 0.1 * i, 6 + i);
    line.push_back({*projectWorldPoint(k, s.worldToCamera, pw), pw});
  }
  try {
    solveLidarToCamera(line, k, s.lidarToWorld);
    FAIL();
  } catch (const DegenerateInput& e) {
    EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos) << e.what();
  }
  // All the same point.
  std::vector<Correspondence> same(8, pairs[0]);
  EXPECT_THROW(solveLidarToCamera(same, k, s.lidarToWorld), DegenerateInput);
  // Invalid intrinsics and NaN pose.
  EXPECT_THROW(solveLidarToCamera(pairs, CameraIntrinsics{}, s.lidarToWorld), InvalidArgument);
  Eigen::Isometry3d bad = s.lidarToWorld;
  bad(0, 3) = std::nan("");
  EXPECT_THROW(solveLidarToCamera(pairs, k, bad), InvalidArgument);
  // Pixels that no single pose explains (shuffled).
  auto shuffled = pairs;
  for (std::size_t i = 0; i < shuffled.size(); ++i)
    shuffled[i].pixel = pairs[(i * 5 + 3) % pairs.size()].pixel;
  EXPECT_THROW(solveLidarToCamera(shuffled, k, s.lidarToWorld), DegenerateInput);
}

TEST(PnpSolver, PairsFileRoundTripAndBadLines) {
  test::TempDir dir("pnp_pairs");
  const Scene s = makeScene();
  std::mt19937 rng(11);
  const auto pairs = makePairs(s, hdCamera(), 7, 0.5, rng);
  writeCorrespondences(dir / "p.txt", pairs);
  const auto back = readCorrespondences(dir / "p.txt");
  ASSERT_EQ(back.size(), pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_NEAR((back[i].pixel - pairs[i].pixel).norm(), 0, 1e-3);
    EXPECT_NEAR((back[i].world - pairs[i].world).norm(), 0, 1e-5);
  }
  std::ofstream(dir / "c.txt") << "# picks\n\n 10 20 1 2 3 # first\r\n11\t21\t1.5\t2\t3\n";
  const auto c = readCorrespondences(dir / "c.txt");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[1].pixel, Eigen::Vector2d(11, 21));
  EXPECT_EQ(c[1].world, Eigen::Vector3d(1.5, 2, 3));

  auto expectBad = [&](const std::string& text, const std::string& what) {
    std::ofstream(dir / "bad.txt") << text;
    try {
      readCorrespondences(dir / "bad.txt");
      FAIL() << text;
    } catch (const FormatError& e) {
      EXPECT_EQ(e.file(), (dir / "bad.txt").string());
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expectBad("1 2 3 4 5\n1 2 3 4\n", "line 2");
  expectBad("1 2 3 4 5 6\n", "more than 5");
  expectBad("1 2 x 4 5\n", "not a number");
  expectBad("1 2 nan 4 5\n", "NaN");
  expectBad("1 2 3 4 1e999\n", "line 1");
  EXPECT_THROW(readCorrespondences(dir / "missing.txt"), FormatError);
  EXPECT_THROW(readCorrespondences(dir.path()), FormatError);
}

}  // namespace
}  // namespace s4d::calib
