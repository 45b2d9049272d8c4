// The headless map, register and trajcheck commands through their registry entries.

#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "command_runner.h"
#include "core/commands/command.h"
#include "core/mapping/scene_mesh.h"
#include "core/pointcloud/pcd.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/synth/generator.h"
#include "cached_capture.h"
#include "test_support.h"

namespace s4d::cli {
namespace {

namespace fs = std::filesystem;

const fs::path& sequence() {
  static test::TempDir dir("cmd_map");
  static const bool made = [] {
    test::generateCaptureCached(synth::lightSynthOptions(6), dir.path() / "seq001_synth");
    return true;
  }();
  (void)made;
  return dir.path();
}

TEST(MapCommand, WritesMapAndMeshAndRefusesToOverwrite) {
  const fs::path seq = sequence() / "seq001_synth";
  std::string out, err;
  ASSERT_EQ(runNamedCommand("map",
                            {seq.string(), "--voxel", "0.1", "--frame-stride", "3", "--mesh",
                             "--mesh-voxel", "0.1", "--json"},
                            out, err),
            kExitOk)
      << err;
  const auto j = nlohmann::json::parse(out);
  const fs::path mapFile = seq / "lidar_data" / "seq001_synth_map.pcd";
  const fs::path meshFile = seq / "lidar_data" / "seq001_synth_mesh.ply";
  EXPECT_EQ(fs::path(j["out"].get<std::string>()), mapFile);
  EXPECT_EQ(j["frames_used"].get<int>(), 40);
  EXPECT_GT(j["points"].get<int>(), 5000);
  EXPECT_GT(j["voxels"].get<int>(), j["points"].get<int>());
  EXPECT_TRUE(j.contains("carved_voxels"));
  EXPECT_EQ(readPcd(mapFile).cloud.size(), j["points"].get<std::size_t>());
  const TriangleMesh mesh = mapping::readMeshPly(meshFile);
  EXPECT_EQ(mesh.faces.size(), j["mesh"]["faces"].get<std::size_t>());
  EXPECT_GT(mesh.faces.size(), 1000u);
  // A second run keeps the files unless --force.
  EXPECT_EQ(runNamedCommand("map", {seq.string(), "--voxel", "0.1"}, out, err), kExitUsage);
  EXPECT_NE(err.find("--force"), std::string::npos);
  EXPECT_EQ(runNamedCommand("map",
                            {seq.string(), "--voxel", "0.1", "--frame-stride", "6", "--force",
                             "--out", (sequence() / "other.pcd").string()},
                            out, err),
            kExitOk)
      << err;
  EXPECT_TRUE(fs::exists(sequence() / "other.pcd"));
  EXPECT_EQ(runNamedCommand("map", {seq.string(), "--voxel", "-1"}, out, err), kExitUsage);
}

TEST(MapCommand, MissingTrajectoryIsBadInput) {
  test::TempDir dir("cmd_map_bad");
  fs::create_directories(dir / "seq" / "lidar_data" / "lidar_frames_rot");
  std::string out, err;
  EXPECT_EQ(runNamedCommand("map", {(dir / "seq").string()}, out, err), kExitBadInput);
  EXPECT_NE(err.find("lidar_trajectory.txt"), std::string::npos) << err;
}

TEST(RegisterCommand, PcdAndPlyCopiesGiveTheSameTransform) {
  const fs::path lidar = test::sharedTestData() / "lidar";
  std::string out, err;
  ASSERT_EQ(runNamedCommand("register",
                            {(lidar / "scan_pair_fast_gicp" / "251371071.pcd").string(),
                             (lidar / "scan_pair_fast_gicp" / "251370668.pcd").string(), "--json"},
                            out, err),
            kExitOk)
      << err;
  const auto a = nlohmann::json::parse(out);
  ASSERT_EQ(runNamedCommand("register",
                            {(lidar / "scan_pair_small_gicp_ply" / "source.ply").string(),
                             (lidar / "scan_pair_small_gicp_ply" / "target.ply").string(), "--json",
                             "--method", "gicp", "--max-iterations", "64"},
                            out, err),
            kExitOk)
      << err;
  const auto b = nlohmann::json::parse(out);
  ASSERT_EQ(a["transform"].size(), 4u);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      EXPECT_NEAR(a["transform"][r][c].get<double>(), b["transform"][r][c].get<double>(), 1e-4);
  EXPECT_EQ(a["transform"][3][3].get<double>(), 1.0);
  EXPECT_GT(a["fitness"].get<double>(), 0.85);
  // Plain text: four matrix rows and the fitness line.
  ASSERT_EQ(runNamedCommand(
                "register",
                {(lidar / "scan_pair_fast_gicp" / "251371071.pcd").string(),
                 (lidar / "scan_pair_fast_gicp" / "251370668.pcd").string(), "--method", "icp"},
                out, err),
            kExitOk);
  EXPECT_NE(out.find("fitness"), std::string::npos);
  EXPECT_EQ(runNamedCommand("register", {"a.pcd", "b.pcd", "--method", "lm"}, out, err),
            kExitUsage);
  EXPECT_EQ(runNamedCommand("register", {"/nonexistent/a.pcd", "/nonexistent/b.pcd"}, out, err),
            kExitBadInput);
}

TEST(TrajcheckCommand, ChecksAndWritesNothingForAGoodTrajectory) {
  const fs::path seq = sequence() / "seq001_synth";
  const fs::path project = sequence() / "p.s4dproj";
  std::string out, err;
  ASSERT_EQ(
      runNamedCommand("trajcheck",
                      {seq.string(), "--stride", "10", "--project", project.string(), "--json"},
                      out, err),
      kExitOk)
      << err;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["frames_checked"].get<int>(), 12);
  EXPECT_TRUE(j["flagged"].empty()) << out;
  EXPECT_EQ(j["review_items_written"].get<int>(), 0);
  ProjectStore store(project);
  EXPECT_TRUE(store.list(annotation_kinds::kReviewItem, "trajcheck/").empty());
  EXPECT_EQ(runNamedCommand("trajcheck", {seq.string(), "--stride", "0"}, out, err), kExitUsage);
}

}  // namespace
}  // namespace s4d::cli
