// The calibration session against closed-form cases: pairs projected through a known
// lidar2cam from one or several LiDAR frames (the sensor moving between them), every edit
// one undo step, bad picks refused with nothing stored, the ground plane and R_WI stored
// and read back, and malformed stored values skipped.
#include "core/calib/calibration_session.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/base/job.h"
#include "core/points/ground_plane.h"
#include "core/project/annotation_kinds.h"
#include "core/project/command.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "test_support.h"

namespace s4d::calib {
namespace {

namespace ak = annotation_kinds;

CameraIntrinsics camera() {
  CameraIntrinsics k;
  k.width = 1280;
  k.height = 720;
  k.fx = 400;
  k.fy = 399.84;
  k.cx = 647.68;
  k.cy = 357.12;
  k.dist = {-0.06, 0.008, 0.0004, -0.0003, 0.0};
  return k;
}

Eigen::Isometry3d pose(double yaw, double pitch, const Eigen::Vector3d& t) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  p.translation() = t;
  return p;
}

TimedPose timedPose(double time, const Eigen::Isometry3d& p) {
  TimedPose t;
  t.time = time;
  t.translation = p.translation();
  t.rotation = Eigen::Quaterniond(p.linear());
  return t;
}

// A LiDAR looking along +X with the camera rotated to OpenCV axes (z forward).
Eigen::Isometry3d trueLidarToCamera() {
  Eigen::Isometry3d c = Eigen::Isometry3d::Identity();
  c.linear() << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  c.linear() = c.linear() * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  c.translation() = Eigen::Vector3d(0.04, -0.11, -0.06);
  return c;
}

struct CalibrationSessionTest : ::testing::Test {
  test::TempDir dir{"calibsession"};
  ProjectStore store{dir.path() / "p.s4dproj"};
  UndoStack undo{store};
  CalibrationSession session{store,
                             [this](std::unique_ptr<Command> c) { undo.push(std::move(c)); }};
  Trajectory traj;
  CalibrationSessionTest() {
    for (int i = 0; i < 10; ++i)
      traj.push_back(timedPose(0.05 * i, pose(0.1 * i, 0.02, {0.3 * i, 0.1 * i, 1.5})));
  }
  // A pixel of `frame` at a random point 3..20 m in front of the camera, with noise.
  void pick(int frame, std::mt19937& rng, double noisePx) {
    std::uniform_real_distribution<double> u(-1, 1), depth(3, 20);
    std::normal_distribution<double> noise(0, noisePx);
    const Eigen::Isometry3d worldToCam =
        trueLidarToCamera() * traj[static_cast<std::size_t>(frame)].isometry().inverse();
    for (;;) {
      const double z = depth(rng);
      const Eigen::Vector3d pc(u(rng) * 1.3 * z, u(rng) * 0.7 * z, z);
      const Eigen::Vector3d pw = worldToCam.inverse() * pc;
      const auto px = projectWorldPoint(camera(), worldToCam, pw);
      if (!px || px->x() < 0 || px->y() < 0 || px->x() >= 1280 || px->y() >= 720) continue;
      session.addPair(frame * 3, frame, *px + Eigen::Vector2d(noise(rng), noise(rng)), pw);
      return;
    }
  }
};

TEST_F(CalibrationSessionTest, PairsOfOneFrameGiveTheTrueExtrinsicsAndTheSolverOfThePnpCommand) {
  std::mt19937 rng(3);
  for (int i = 0; i < 12; ++i) pick(4, rng, 1.0);
  ASSERT_EQ(session.pairs().size(), 12u);
  EXPECT_EQ(session.pairs().front().key, "1");
  EXPECT_EQ(session.pairs().back().key, "12");
  const CalibSolve s = session.solve(camera(), traj);
  EXPECT_EQ(s.referenceFrame, 4);
  EXPECT_LT(rotationErrorDeg(s.result.lidarToCamera, trueLidarToCamera()), 0.3);
  EXPECT_LT(translationError(s.result.lidarToCamera, trueLidarToCamera()), 0.03);
  EXPECT_EQ(s.result.inlierCount, 12);
  EXPECT_LT(s.result.inlierRmsPx, 2.0);
  ASSERT_TRUE(s.residualOf("7"));
  EXPECT_LT(s.residualOf("7")->errorPx, 5.0);
  // The same pairs straight into the solver `pnp` uses: the same numbers.
  std::vector<Correspondence> direct;
  for (const CalibPair& p : session.pairs()) direct.push_back({p.pixel, p.point});
  const PnpResult r = solveLidarToCamera(direct, camera(), traj[4].isometry());
  EXPECT_LT((r.lidarToCamera.matrix() - s.result.lidarToCamera.matrix()).cwiseAbs().maxCoeff(),
            1e-12);
}

TEST_F(CalibrationSessionTest, PairsOfSeveralFramesFollowTheSensor) {
  std::mt19937 rng(5);
  for (int f : {2, 2, 2, 2, 2, 6, 6, 6, 9, 9, 9, 9, 9}) pick(f, rng, 0.5);
  const CalibSolve s = session.solve(camera(), traj, PnpMethod::EpnpLm);
  EXPECT_EQ(s.referenceFrame, 2);  // 5 picks on 2 and 9: the lower frame
  EXPECT_LT(rotationErrorDeg(s.result.lidarToCamera, trueLidarToCamera()), 0.2);
  EXPECT_LT(translationError(s.result.lidarToCamera, trueLidarToCamera()), 0.02);
  EXPECT_EQ(s.result.inlierCount, 13);
}

TEST_F(CalibrationSessionTest, StoredExtrinsicsUndoToThePreviousValue) {
  std::mt19937 rng(7);
  for (int i = 0; i < 8; ++i) pick(1, rng, 0.3);
  const std::size_t steps = undo.count();
  const CalibSolve s = session.solve(camera(), traj);
  session.storeExtrinsics(s);
  EXPECT_EQ(undo.count(), steps + 1);
  ASSERT_TRUE(session.extrinsics());
  EXPECT_LT(
      (session.extrinsics()->lidarToCamera - s.result.lidarToCamera.matrix()).cwiseAbs().maxCoeff(),
      1e-12);
  EXPECT_EQ(session.extrinsics()->pairs, 8);
  EXPECT_EQ(session.extrinsics()->inliers, 8);
  // The row-major 4x4 the overlays read.
  const auto stored = store.get(ak::kExtrinsics, "lidar2cam");
  ASSERT_TRUE(stored);
  const auto j = nlohmann::json::parse(*stored);
  ASSERT_EQ(j["matrix"].size(), 16u);
  EXPECT_EQ(j["matrix"][3].get<double>(), s.result.lidarToCamera.matrix()(0, 3));
  EXPECT_EQ(j["matrix"][4].get<double>(), s.result.lidarToCamera.matrix()(1, 0));
  ASSERT_TRUE(undo.undo());
  session.reload();
  EXPECT_FALSE(session.extrinsics());
  EXPECT_FALSE(store.get(ak::kExtrinsics, "lidar2cam"));
}

TEST_F(CalibrationSessionTest, AddReplaceDeleteAreOneUndoStepEach) {
  const std::string a = session.addPair(10, 2, {100, 200}, {1, 2, 3});
  const std::string b = session.addPair(11, 2, {300, 400}, {4, 5, 6});
  EXPECT_EQ(undo.count(), 2u);
  session.replacePair(a, 12, 3, {110, 210}, {1.5, 2, 3});
  ASSERT_TRUE(session.find(a));
  EXPECT_EQ(session.find(a)->videoFrame, 12);
  EXPECT_EQ(session.find(a)->lidarFrame, 3);
  EXPECT_EQ(session.find(a)->point, Eigen::Vector3d(1.5, 2, 3));
  session.deletePair(b);
  EXPECT_FALSE(session.find(b));
  EXPECT_EQ(undo.count(), 4u);
  undo.undo();
  session.reload();
  ASSERT_TRUE(session.find(b));
  EXPECT_EQ(session.find(b)->pixel, Eigen::Vector2d(300, 400));
  undo.undo();
  session.reload();
  EXPECT_EQ(session.find(a)->pixel, Eigen::Vector2d(100, 200));
  undo.undo();
  undo.undo();
  session.reload();
  EXPECT_TRUE(session.pairs().empty());
  // Keys follow the stored pairs (a push drops the redo steps), so "1" is free again.
  EXPECT_EQ(session.addPair(0, 0, {1, 1}, {1, 1, 1}), "1");
}

TEST_F(CalibrationSessionTest, BadPicksAndTooFewOrCollinearPairsAreRefusedWithNothingStored) {
  const double nan = std::nan("");
  EXPECT_THROW(session.addPair(0, 0, {nan, 1}, {1, 2, 3}), InvalidArgument);
  EXPECT_THROW(session.addPair(0, 0, {1, 1}, {1, nan, 3}), InvalidArgument);
  EXPECT_THROW(session.addPair(-1, 0, {1, 1}, {1, 2, 3}), InvalidArgument);
  EXPECT_THROW(session.replacePair("99", 0, 0, {1, 1}, {1, 2, 3}), InvalidArgument);
  EXPECT_THROW(session.deletePair("99"), InvalidArgument);
  EXPECT_EQ(undo.count(), 0u);
  EXPECT_THROW(session.solve(camera(), traj), DegenerateInput);  // none picked
  std::mt19937 rng(9);
  for (int i = 0; i < 3; ++i) pick(0, rng, 0.5);
  try {
    session.solve(camera(), traj);
    FAIL() << "three pairs solved";
  } catch (const DegenerateInput& e) {
    EXPECT_NE(std::string(e.what()).find("at least 6"), std::string::npos) << e.what();
  }
  // Eight points on one line through the scene.
  for (const CalibPair& p : std::vector<CalibPair>(session.pairs())) session.deletePair(p.key);
  for (int i = 0; i < 8; ++i)
    session.addPair(0, 0, {100.0 + 50 * i, 100.0 + 30 * i}, {2.0 + i, 0.5 * i, 1.0});
  EXPECT_THROW(session.solve(camera(), traj), DegenerateInput);
  // A pair whose frame has no pose.
  session.addPair(0, 40, {5, 5}, {1, 1, 1});
  EXPECT_THROW(solveInputs(session.pairs(), traj, 0), InvalidArgument);
  EXPECT_FALSE(store.get(ak::kExtrinsics, "lidar2cam"));
}

TEST_F(CalibrationSessionTest, GroundPlaneStoredEditedAndUndone) {
  PointCloud cloud;
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-5, 5);
  std::normal_distribution<float> n(0, 0.01f);
  // z = 0.02 x - 1.3 (about 1.1 degrees tilt)
  for (int i = 0; i < 3000; ++i) {
    const float x = u(rng), y = u(rng);
    cloud.xyz.emplace_back(x, y, 0.02f * x - 1.3f + n(rng));
  }
  NullJobContext job;
  const points::GroundPlane g = points::fitGroundPlane(cloud, {}, job);
  session.storeGround(g);
  ASSERT_TRUE(session.ground());
  EXPECT_NEAR(session.ground()->height(), g.height, 1e-12);
  EXPECT_NEAR(session.ground()->height(), -1.3, 0.01);
  EXPECT_NEAR(session.ground()->tiltDeg, std::atan(0.02) * 180 / M_PI, 0.1);
  EXPECT_EQ(session.ground()->inliers, static_cast<int>(g.inliers.size()));
  EXPECT_NEAR(session.ground()->normal.dot(g.normal), 1.0, 1e-12);
  session.setGroundHeight(-1.25);
  EXPECT_DOUBLE_EQ(session.ground()->d, 1.25);
  EXPECT_NEAR(session.ground()->normal.dot(g.normal), 1.0, 1e-12);  // the normal stays
  EXPECT_THROW(session.setGroundHeight(std::nan("")), InvalidArgument);
  undo.undo();
  session.reload();
  EXPECT_NEAR(session.ground()->d, g.offset, 1e-12);
  undo.undo();
  session.reload();
  EXPECT_FALSE(session.ground());
  EXPECT_THROW(session.setGroundHeight(0), InvalidArgument);
}

TEST_F(CalibrationSessionTest, ImuToWorldFromFramesWithBothPositions) {
  const double yaw = 0.3;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d t(1.0, -2.0, 0.1);
  std::vector<std::optional<Eigen::Vector3d>> imu, lidar;
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3d p(std::cos(0.2 * i) * 3, std::sin(0.15 * i) * 2, 0.9);
    imu.push_back(p);
    lidar.push_back(r * p + t);
  }
  imu[3].reset();                         // a frame without the IMU
  lidar[7].reset();                       // a frame without performer points
  lidar[8] = Eigen::Vector3d(50, 50, 0);  // would spoil the fit if it were paired wrongly
  imu[8].reset();
  const ImuAlignment a = alignImuToPerformer(imu, lidar);
  EXPECT_NEAR(a.yawRad, yaw, 1e-9);
  EXPECT_NEAR((a.translation.head<2>() - t.head<2>()).norm(), 0, 1e-9);
  EXPECT_LT(a.rmsErrorXY, 1e-9);
  session.storeImuWorld(a, 37);
  ASSERT_TRUE(session.imuWorld());
  EXPECT_LT((session.imuWorld()->rotation - r).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(session.imuWorld()->yawDeg, yaw * 180 / M_PI, 1e-7);
  EXPECT_EQ(session.imuWorld()->samples, 37);
  // Standing still: the heading is not observable.
  std::vector<std::optional<Eigen::Vector3d>> still(10, Eigen::Vector3d(1, 1, 1));
  EXPECT_THROW(alignImuToPerformer(still, still), InvalidArgument);
  undo.undo();
  session.reload();
  EXPECT_FALSE(session.imuWorld());
}

TEST(CalibrationValues, MalformedStoredValuesAreSkipped) {
  EXPECT_FALSE(parsePairValue("1", "not json"));
  EXPECT_FALSE(parsePairValue("1", R"({"frame": 1, "pixel": [1], "point": [1, 2, 3]})"));
  EXPECT_FALSE(parsePairValue("1", R"({"frame": 1, "pixel": [1, 2], "point": [1, "a", 3]})"));
  EXPECT_FALSE(parsePairValue("1", R"({"pixel": [1, 2], "point": [1, 2, 3]})"));
  EXPECT_FALSE(parsePairValue("1", R"({"frame": -2, "pixel": [1, 2], "point": [1, 2, 3]})"));
  const auto p = parsePairValue("4", R"({"frame": 7, "pixel": [1.5, 2], "point": [1, 2, 3]})");
  ASSERT_TRUE(p);  // the documented shape, without lidar_frame
  EXPECT_EQ(p->videoFrame, 7);
  EXPECT_EQ(p->lidarFrame, 0);
  EXPECT_FALSE(parseExtrinsicsValue(R"({"matrix": [1, 2, 3]})"));
  EXPECT_FALSE(parseGroundValue(R"({"normal": [0, 0, 0], "d": 1})"));
  EXPECT_FALSE(parseGroundValue(R"({"normal": [0, 0, 1]})"));
  EXPECT_FALSE(parseImuWorldValue(R"({"matrix": [1, 0, 0, 0, 1, 0, 0, 0]})"));

  test::TempDir dir{"calibvalues"};
  ProjectStore store{dir.path() / "p.s4dproj"};
  store.put(ak::kCorrespondence, "1", R"({"frame": 1, "pixel": [1, 2], "point": [1, 2, 3]})");
  store.put(ak::kCorrespondence, "2", R"({"frame": 1, "pixel": [1, 2]})");
  store.put(ak::kExtrinsics, "lidar2cam", R"({"matrix": "identity"})");
  CalibrationSession session(store, [](std::unique_ptr<Command>) {});
  EXPECT_EQ(session.pairs().size(), 1u);
  EXPECT_EQ(session.unreadableEntries(), 1);
  EXPECT_FALSE(session.extrinsics());
}

}  // namespace
}  // namespace s4d::calib
