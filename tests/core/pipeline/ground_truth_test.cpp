// ground_truth/smpl_gt.npz written by numpy: the reader's errors name the file, and rows pair
// with frames by lidar_tstamps (a gap, a labels file covering part of the capture).
#include "core/pipeline/ground_truth.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "core/base/error.h"
#include "core/sequence/lidar_timeline.h"
#include "test_support.h"

namespace s4d::pipeline {
namespace {

TEST(GroundTruth, BadFilesAreFormatErrorsNamingTheFile) {
  test::TempDir dir("gt");
  const auto p = [&](const char* n) { return (dir.path() / n).string(); };
  const auto r = test::runPython(
      "import numpy as np\n"
      "np.savez('" +
      p("nan.npz") +
      "', poses=np.full((3,72), np.nan), trans=np.zeros((3,3)), betas=np.zeros(10))\n"
      "np.savez('" +
      p("shape.npz") +
      "', poses=np.zeros((3,69)), trans=np.zeros((3,3)), betas=np.zeros(10))\n"
      "np.savez('" +
      p("missing.npz") +
      "', poses=np.zeros((3,72)), betas=np.zeros(10))\n"
      "np.savez('" +
      p("stamps.npz") +
      "', poses=np.zeros((3,72)), trans=np.zeros((3,3)), betas=np.zeros(10), "
      "lidar_tstamps=np.zeros(2))\n"
      "np.savez('" +
      p("good.npz") +
      "', poses=np.arange(216.).reshape(3,72), trans=np.ones((3,3)), betas=np.arange(10.),"
      " lidar_tstamps=np.array([100.0, 100.05, 100.1]))\n");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  for (const char* name : {"nan.npz", "shape.npz", "missing.npz", "stamps.npz"}) {
    try {
      readGroundTruth(dir.path() / name);
      ADD_FAILURE() << name;
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  const GroundTruthMotion g = readGroundTruth(dir.path() / "good.npz");
  ASSERT_EQ(g.motion.poses.size(), 3u);
  EXPECT_EQ(g.motion.poses[1][0], 72.0);
  EXPECT_EQ(g.motion.trans[2].z(), 1.0);
  EXPECT_EQ(g.motion.betas[9], 9.0);
  EXPECT_EQ(g.lidarTimes, (std::vector<double>{100.0, 100.05, 100.1}));
  std::filesystem::resize_file(dir.path() / "good.npz", 300);  // truncated
  EXPECT_THROW(readGroundTruth(dir.path() / "good.npz"), FormatError);
}

GroundTruthMotion truthAt(const std::vector<double>& times) {
  GroundTruthMotion g;
  g.file = "smpl_gt.npz";
  for (std::size_t k = 0; k < times.size(); ++k) {
    SmplPose pose{};
    pose[0] = double(k);
    g.motion.poses.push_back(pose);
    g.motion.trans.emplace_back(double(k), 0, 0);
  }
  g.lidarTimes = times;
  return g;
}

TEST(GroundTruth, RowsPairWithFramesByTime) {
  const GroundTruthMotion g = truthAt({100.0, 100.05, 100.1, 100.15, 100.2});
  // A labels file covering frames 2..4, its times rounded as "%.3f".
  const auto rows = truthRowsAt(g, {100.1004, 100.1496, 100.2}, 0.0125);
  EXPECT_EQ(rows, (std::vector<int>{2, 3, 4}));
  const auto part = truthAtTimes(g, {100.1, 100.15}, 0.0125);
  ASSERT_TRUE(part);
  EXPECT_EQ(part->trans[0].x(), 2.0);
  std::string why;
  EXPECT_FALSE(truthAtTimes(g, {100.1, 100.175}, 0.0125, &why));
  EXPECT_NE(why.find("smpl_gt.npz"), std::string::npos) << why;
  EXPECT_NE(why.find("t=100.175"), std::string::npos) << why;
}

TEST(GroundTruth, WithoutStampsRowsPairByPositionOnlyWhenTheCountsAgree) {
  GroundTruthMotion g = truthAt({1, 2, 3});
  g.lidarTimes.clear();
  EXPECT_EQ(truthRowsAt(g, {5, 6, 7}, 0.01), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(truthRowsAt(g, {5, 6}, 0.01), (std::vector<int>{-1, -1}));
}

TEST(GroundTruth, FrameIdsFollowTheCaptureFramesAcrossAGap) {
  const GroundTruthMotion g = truthAt({100.0, 100.05, 100.1, 100.15});
  LidarTimeline lidar;
  lidar.times = {100.0, 100.05, 100.1, 100.15};
  lidar.fileOfSlot = {0, -1, 1, 2};  // frame 1 lost its file
  lidar.gaps = {1};
  lidar.tolerance = 0.0125;
  EXPECT_EQ(truthFrameIds(g, lidar), (std::vector<std::int64_t>{0, 1, 2, 3}));
  lidar.times.pop_back();
  lidar.fileOfSlot.pop_back();
  EXPECT_EQ(truthFrameIds(g, lidar), (std::vector<std::int64_t>{0, 1, 2, -1}));
}

}  // namespace
}  // namespace s4d::pipeline
