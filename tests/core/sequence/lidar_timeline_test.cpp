// LiDAR frames paired by time: known answers for a complete capture, a missing file, a file
// at no pose's time, a repeated time, and captures without a trajectory.
#include "core/sequence/lidar_timeline.h"

#include <cmath>

#include <gtest/gtest.h>

namespace s4d {
namespace {

std::vector<double> framesAt20Hz(std::size_t n, double t0 = 1634710215.0) {
  std::vector<double> t;
  for (std::size_t i = 0; i < n; ++i) t.push_back(t0 + 0.05 * double(i));
  return t;
}

Trajectory posesAt(const std::vector<double>& times) {
  Trajectory traj;
  for (std::size_t i = 0; i < times.size(); ++i) {
    TimedPose p;
    p.time = times[i];
    p.frameId = int(i);
    traj.push_back(p);
  }
  return traj;
}

TEST(LidarTimeline, ACompleteCapturePairsEveryFileWithItsPose) {
  const auto t = framesAt20Hz(100);
  const LidarTimeline tl = pairLidarFrames(t, posesAt(t));
  ASSERT_EQ(tl.size(), 100u);
  EXPECT_TRUE(tl.gaps.empty());
  EXPECT_TRUE(tl.unmatchedFiles.empty());
  for (std::size_t i = 0; i < 100; ++i) EXPECT_EQ(tl.fileOfSlot[i], std::ptrdiff_t(i));
  EXPECT_NEAR(tl.period, 0.05, 1e-6);  // epoch seconds carry ~1e-7 s
  EXPECT_EQ(tl.gapText(), "");
}

TEST(LidarTimeline, AMissingFileIsAGapAndLaterFramesKeepTheirIndex) {
  const auto poses = framesAt20Hz(120);
  std::vector<double> files = poses;
  files.erase(files.begin() + 57);
  const LidarTimeline tl = pairLidarFrames(files, posesAt(poses));
  ASSERT_EQ(tl.size(), 120u);
  EXPECT_EQ(tl.gaps, std::vector<std::size_t>{57});
  EXPECT_FALSE(tl.hasFile(57));
  EXPECT_EQ(tl.fileOfSlot[56], 56);
  EXPECT_EQ(tl.fileOfSlot[58], 57);  // the file after the hole sits in its own frame
  EXPECT_EQ(tl.fileOfSlot[119], 118);
  EXPECT_EQ(tl.gapText(), "1 gap: frame 57 (t=1634710217.850)");
}

TEST(LidarTimeline, NamesRoundedToMillisecondsStillMatch) {
  const auto poses = framesAt20Hz(10, 1634710215.0004);
  std::vector<double> files;
  for (double t : poses) files.push_back(std::round(t * 1000) / 1000);  // "%.3f" names
  const LidarTimeline tl = pairLidarFrames(files, posesAt(poses));
  EXPECT_TRUE(tl.gaps.empty());
  EXPECT_TRUE(tl.unmatchedFiles.empty());
}

TEST(LidarTimeline, AFileAtNoPoseTimeOrATimeTwiceIsUnmatched) {
  const auto poses = framesAt20Hz(20);
  std::vector<double> files = poses;
  files.insert(files.begin() + 5, poses[4] + 0.025);  // between two poses
  files.insert(files.begin() + 11, poses[9]);         // frame 9 twice
  files.push_back(poses.back() + 1.0);                // after the trajectory ends
  const LidarTimeline tl = pairLidarFrames(files, posesAt(poses));
  EXPECT_TRUE(tl.gaps.empty());
  EXPECT_EQ(tl.unmatchedFiles, (std::vector<std::size_t>{5, 11, 22}));
}

TEST(LidarTimeline, WithoutATrajectoryASkippedStepPutsTheLostFramesBack) {
  auto files = framesAt20Hz(30);
  files.erase(files.begin() + 10, files.begin() + 13);  // frames 10, 11, 12 lost
  const LidarTimeline tl = pairLidarFrames(files, {});
  ASSERT_EQ(tl.size(), 30u);
  EXPECT_EQ(tl.gaps, (std::vector<std::size_t>{10, 11, 12}));
  EXPECT_NEAR(tl.times[11], 1634710215.0 + 0.55, 1e-6);
  EXPECT_EQ(tl.fileOfSlot[13], 10);
  EXPECT_EQ(tl.gapText(1), "3 gaps: frame 10 (t=1634710215.500), ...");
}

TEST(LidarTimeline, WithoutATrajectoryJitterIsNotAGap) {
  std::vector<double> files;
  for (int i = 0; i < 50; ++i) files.push_back(100.0 + 0.1 * i + (i % 2 ? 0.012 : -0.012));
  const LidarTimeline tl = pairLidarFrames(files, {});
  EXPECT_EQ(tl.size(), 50u);
  EXPECT_TRUE(tl.gaps.empty());
}

TEST(LidarTimeline, APoseWithoutFilesEverywhereIsAllGaps) {
  const LidarTimeline tl = pairLidarFrames({5.0}, posesAt(framesAt20Hz(3, 100.0)));
  EXPECT_EQ(tl.gaps.size(), 3u);
  EXPECT_EQ(tl.unmatchedFiles, std::vector<std::size_t>{0});
}

}  // namespace
}  // namespace s4d
