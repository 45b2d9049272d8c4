// Pairing frames with poses: bad inputs give a FormatError naming the file.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/base/error.h"
#include "core/mapping/map_input.h"
#include "core/mapping/scene_map.h"
#include "synth_fixture.h"
#include "test_support.h"

namespace s4d::mapping {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> readLines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

void writeLines(const fs::path& p, const std::vector<std::string>& lines) {
  std::ofstream out(p);
  for (const auto& l : lines) out << l << "\n";
}

// A sequence folder with the first `frames` frames and poses of the light capture.
fs::path smallSequence(const s4d::test::TempDir& dir, std::size_t frames) {
  const fs::path src = test::lightSequence() / "lidar_data";
  const fs::path seq = dir.path() / "seq";
  fs::create_directories(seq / "lidar_data" / "lidar_frames_rot");
  std::vector<fs::path> pcds;
  for (const auto& e : fs::directory_iterator(src / "lidar_frames_rot")) pcds.push_back(e.path());
  std::sort(pcds.begin(), pcds.end());
  for (std::size_t i = 0; i < frames; ++i)
    fs::copy_file(pcds[i], seq / "lidar_data" / "lidar_frames_rot" / pcds[i].filename());
  auto lines = readLines(src / "lidar_trajectory.txt");
  lines.resize(frames);
  writeLines(seq / "lidar_data" / "lidar_trajectory.txt", lines);
  return seq;
}

void expectFormatErrorNaming(const fs::path& seq, const std::string& name) {
  try {
    NullJobContext job;
    buildSceneMap(openSequenceMapInput(seq), SceneMapOptions{}, job);
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

TEST(MapInput, PairsFramesWithPoses) {
  s4d::test::TempDir dir("map_input");
  const fs::path seq = smallSequence(dir, 5);
  const MapInput in = openSequenceMapInput(seq);
  ASSERT_EQ(in.size(), 5u);
  EXPECT_NEAR(in.poses[3].time, in.frames->time(3), 1e-3);
  EXPECT_EQ(in.worldFrame(2)->size(), in.frames->frame(2)->size());
}

TEST(MapInput, FramesDirectlyInLidarDataArePaired) {
  s4d::test::TempDir dir("map_input");
  const fs::path seq = smallSequence(dir, 5);
  const fs::path lidar = seq / "lidar_data";
  for (const auto& e : fs::directory_iterator(lidar / "lidar_frames_rot"))
    fs::rename(e.path(), lidar / e.path().filename());
  fs::remove(lidar / "lidar_frames_rot");
  std::ofstream(lidar / "seq_map.pcd") << "not a frame\n";  // skipped: no time in its name
  const MapInput in = openSequenceMapInput(seq);
  EXPECT_EQ(in.framesDir, lidar);
  ASSERT_EQ(in.size(), 5u);
  EXPECT_NEAR(in.poses[4].time, in.frames->time(4), 1e-3);
}

// An accepted refinement replaces a frame's pose; the frame's world points follow it by
// new * old^-1, other frames stay the cached clouds themselves.
TEST(MapInput, RefinedPoseMovesItsFramePoints) {
  s4d::test::TempDir dir("map_input");
  MapInput in = openSequenceMapInput(smallSequence(dir, 4));
  const auto original = in.frames->frame(2);
  const Eigen::Isometry3d old = in.sensorToWorld(2);
  Trajectory refined = in.poses;
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()));
  refined[2].rotation = turn * refined[2].rotation;
  refined[2].translation += Eigen::Vector3d(0.5, -0.25, 0.1);
  EXPECT_EQ(in.useRefinedPoses(refined), 1u);
  EXPECT_TRUE(in.sensorToWorld(2).isApprox(refined[2].isometry(), 1e-12));
  EXPECT_EQ(in.worldFrame(1).get(), in.frames->frame(1).get());
  const auto moved = in.worldFrame(2);
  ASSERT_EQ(moved->size(), original->size());
  const Eigen::Isometry3d expected = refined[2].isometry() * old.inverse();
  for (std::size_t k = 0; k < original->size(); k += 97) {
    const Eigen::Vector3d want = expected * original->xyz[k].cast<double>();
    EXPECT_LT((moved->xyz[k].cast<double>() - want).norm(), 1e-4) << k;
  }
  // The sensor origin lands on the new pose's origin.
  EXPECT_LT((expected * old.translation() - refined[2].translation).norm(), 1e-9);
  // A second replacement composes with the first; the given pose back undoes both.
  Trajectory given = in.poses;
  given[2].translation = old.translation();
  given[2].rotation = Eigen::Quaterniond(old.rotation());
  EXPECT_EQ(in.useRefinedPoses(given), 1u);
  const auto back = in.worldFrame(2);
  for (std::size_t k = 0; k < original->size(); k += 97)
    EXPECT_LT((back->xyz[k] - original->xyz[k]).norm(), 1e-4) << k;
  refined.pop_back();
  EXPECT_THROW(in.useRefinedPoses(refined), InvalidArgument);
}

// A frame file lost from the folder is a gap: its pose stays, the later frames keep theirs.
TEST(MapInput, AMissingFrameIsAGapNotAShift) {
  s4d::test::TempDir dir("map_input");
  const fs::path seq = smallSequence(dir, 5);
  std::vector<fs::path> pcds;
  for (const auto& e : fs::directory_iterator(seq / "lidar_data" / "lidar_frames_rot"))
    pcds.push_back(e.path());
  std::sort(pcds.begin(), pcds.end());
  const auto lastBefore = openSequenceMapInput(seq).worldFrame(4);
  fs::remove(pcds[2]);
  const MapInput in = openSequenceMapInput(seq);
  ASSERT_EQ(in.size(), 5u);
  EXPECT_EQ(in.gaps, std::vector<std::size_t>{2});
  EXPECT_FALSE(in.hasFrame(2));
  EXPECT_EQ(in.worldFrame(2), nullptr);
  EXPECT_TRUE(in.framePaths()[2].empty());
  EXPECT_EQ(in.framePaths()[3], pcds[3]);
  EXPECT_EQ(in.worldFrame(4)->xyz, lastBefore->xyz);
  EXPECT_NE(in.gapText.find("frame 2"), std::string::npos);
  NullJobContext job;
  EXPECT_EQ(buildSceneMap(in, SceneMapOptions{}, job).stats.framesUsed, 4u);
}

TEST(MapInput, MissingTrajectoryNamesTheFile) {
  s4d::test::TempDir dir("map_input");
  const fs::path seq = smallSequence(dir, 4);
  fs::remove(seq / "lidar_data" / "lidar_trajectory.txt");
  expectFormatErrorNaming(seq, "lidar_trajectory.txt");
  fs::remove_all(seq / "lidar_data" / "lidar_frames_rot");
  expectFormatErrorNaming(seq, "lidar_frames_rot");
}

TEST(MapInput, FrameCountMismatchNamesTheTrajectory) {
  s4d::test::TempDir dir("map_input");
  const fs::path seq = smallSequence(dir, 5);
  auto lines = readLines(seq / "lidar_data" / "lidar_trajectory.txt");
  lines.pop_back();
  writeLines(seq / "lidar_data" / "lidar_trajectory.txt", lines);
  expectFormatErrorNaming(seq, "lidar_trajectory.txt");
}

TEST(MapInput, NanPoseAndShiftedTimesNameTheTrajectory) {
  s4d::test::TempDir dir("map_input");
  const fs::path seq = smallSequence(dir, 5);
  const fs::path traj = seq / "lidar_data" / "lidar_trajectory.txt";
  const auto good = readLines(traj);
  auto lines = good;
  lines[2] = "2 nan 0 0 0 0 0 1 " + lines[2].substr(lines[2].rfind(' ') + 1);
  writeLines(traj, lines);
  expectFormatErrorNaming(seq, "lidar_trajectory.txt");
  // A pose 0.5 s off its frame's time.
  lines = good;
  std::istringstream fields(lines[1]);
  std::vector<std::string> f(9);
  for (auto& x : f) fields >> x;
  f[8] = std::to_string(std::stod(f[8]) + 0.5);
  lines[1] = f[0];
  for (int k = 1; k < 9; ++k) lines[1] += " " + f[k];
  writeLines(traj, lines);
  expectFormatErrorNaming(seq, "lidar_trajectory.txt");
}

TEST(MapInput, TruncatedFrameNamesThePcd) {
  s4d::test::TempDir dir("map_input");
  const fs::path seq = smallSequence(dir, 4);
  fs::path victim;
  for (const auto& e : fs::directory_iterator(seq / "lidar_data" / "lidar_frames_rot"))
    victim = e.path();
  fs::resize_file(victim, fs::file_size(victim) / 2);
  expectFormatErrorNaming(seq, victim.filename().string());
}

TEST(SceneMapOptions, CheckRefusesBadValues) {
  SceneMapOptions o;
  EXPECT_NO_THROW(o.check());
  o.voxelSize = 0;
  EXPECT_THROW(o.check(), InvalidArgument);
  o = {};
  o.rayStride = 0;
  EXPECT_THROW(o.check(), InvalidArgument);
  o = {};
  o.maxPassRatio = -1;
  EXPECT_THROW(o.check(), InvalidArgument);
}

TEST(SceneMap, VoxelCapIsEnforced) {
  s4d::test::TempDir dir("map_input");
  const fs::path seq = smallSequence(dir, 2);
  SceneMapOptions o;
  o.maxVoxels = 100;
  NullJobContext job;
  EXPECT_THROW(buildSceneMap(openSequenceMapInput(seq), o, job), Error);
}

TEST(SceneMap, CancelStops) {
  s4d::test::TempDir dir("map_input");
  const fs::path seq = smallSequence(dir, 3);
  CancellableJobContext job;
  job.cancel();
  EXPECT_THROW(buildSceneMap(openSequenceMapInput(seq), SceneMapOptions{}, job), Cancelled);
}

}  // namespace
}  // namespace s4d::mapping
