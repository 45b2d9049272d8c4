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
