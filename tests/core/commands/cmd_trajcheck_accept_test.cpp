// `trajcheck SEQ --accept FROM:TO --project FILE [--write-trajectory FILE]` through its
// registry entry: accepts the stored proposals of the range (one undo step), writes the
// refined trajectory in the lidar_trajectory.txt format, refuses bad ranges and projects.

#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "command_runner.h"
#include "core/formats/trajectory_io.h"
#include "core/mapping/trajectory_review.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "test_support.h"

namespace s4d::cli {
namespace {

namespace fs = std::filesystem;

struct AcceptFixture {
  test::TempDir dir{"cmd_accept"};
  fs::path seq = dir.path() / "seq";
  fs::path project = dir.path() / "p.s4dproj";
  Trajectory given;

  AcceptFixture() {
    fs::create_directories(seq / "lidar_data");
    for (int i = 0; i < 6; ++i) {
      TimedPose p;
      p.time = 10 + 0.05 * i;
      p.frameId = i;
      p.translation = {double(i), 2, 0};
      given.push_back(p);
    }
    writeSloperTrajectory(seq / "lidar_data" / "lidar_trajectory.txt", given);
    ProjectStore store(project);
    UndoStack undo(store);
    mapping::TrajectoryCheckResult r;
    for (int i : {1, 4}) {
      mapping::FrameCheck f;
      f.frame = std::size_t(i);
      f.frameId = i;
      f.flagged = true;
      f.given = given[std::size_t(i)].isometry();
      f.registered = f.given;
      f.registered.translation().y() = 2.5;
      r.frames.push_back(f);
    }
    mapping::addTrajectoryReview(undo, r);
  }
};

TEST(TrajcheckAcceptCommand, AcceptsTheRangeAndWritesTheRefinedTrajectory) {
  AcceptFixture fx;
  const fs::path out = fx.dir.path() / "refined.txt";
  std::string o, e;
  ASSERT_EQ(runNamedCommand("trajcheck",
                            {fx.seq.string(), "--accept", "0:2", "--project", fx.project.string(),
                             "--write-trajectory", out.string(), "--json"},
                            o, e),
            kExitOk)
      << e;
  const auto j = nlohmann::json::parse(o);
  EXPECT_EQ(j["accepted"].get<int>(), 1);
  EXPECT_EQ(j["already_accepted"].get<int>(), 0);
  const Trajectory refined = readSloperTrajectory(out);
  ASSERT_EQ(refined.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(refined[i].translation.y(), i == 1 ? 2.5 : 2.0, 1e-6) << i;  // 4 not accepted
    EXPECT_NEAR(refined[i].time, fx.given[i].time, 1e-6);
  }
  ProjectStore store(fx.project);
  const auto v = store.get(annotation_kinds::kTrajRefined, "1");
  ASSERT_TRUE(v);
  EXPECT_EQ(nlohmann::json::parse(*v)["state"], "accepted");
  EXPECT_EQ(nlohmann::json::parse(*store.get(annotation_kinds::kTrajRefined, "4"))["state"],
            "proposed");
  UndoStack undo(store);
  EXPECT_NE(undo.undoText().find("Accept refined poses"), std::string::npos) << undo.undoText();
}

TEST(TrajcheckAcceptCommand, RefusesBadRangesAndMissingProjects) {
  AcceptFixture fx;
  std::string o, e;
  EXPECT_EQ(
      runNamedCommand("trajcheck",
                      {fx.seq.string(), "--accept", "3:1", "--project", fx.project.string()}, o, e),
      kExitUsage);
  EXPECT_EQ(runNamedCommand("trajcheck", {fx.seq.string(), "--accept", "0:3"}, o, e), kExitUsage);
  const fs::path missing = fx.dir.path() / "none.s4dproj";
  EXPECT_EQ(
      runNamedCommand("trajcheck",
                      {fx.seq.string(), "--accept", "0:3", "--project", missing.string()}, o, e),
      kExitBadInput);
  EXPECT_NE(e.find("none.s4dproj"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(missing));
}

}  // namespace
}  // namespace s4d::cli
