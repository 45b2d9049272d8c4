// Accepting refined poses: the trajectory check's proposals of a frame range become accepted
// in one undoable step (their review items done), and the sensor trajectory takes exactly
// the accepted poses.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/mapping/refined_trajectory.h"
#include "core/mapping/trajectory_review.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "test_support.h"

namespace s4d::mapping {
namespace {

namespace ak = annotation_kinds;

Trajectory straightLine(std::size_t n) {
  Trajectory t(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i].time = 100.0 + 0.05 * double(i);
    t[i].translation = {double(i), 0, 1};
    t[i].frameId = int(i) + 7;
  }
  return t;
}

// Flags frames 2, 5 and 8 with a registered pose 0.3 m up and turned 10 degrees about z.
TrajectoryCheckResult checkWithFlags(const Trajectory& given) {
  TrajectoryCheckResult r;
  for (std::size_t i = 0; i < given.size(); ++i) {
    FrameCheck f;
    f.frame = i;
    f.frameId = given[i].frameId;
    f.time = given[i].time;
    f.given = given[i].isometry();
    f.registered = f.given;
    if (i == 2 || i == 5 || i == 8) {
      f.flagged = true;
      f.problem = "off";
      f.registered.translation() += Eigen::Vector3d(0, 0, 0.3);
      f.registered.linear() =
          Eigen::AngleAxisd(10 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    }
    r.frames.push_back(f);
  }
  return r;
}

std::string stateOf(ProjectStore& store, const char* kind, const std::string& key) {
  const auto v = store.get(kind, key);
  return v ? nlohmann::json::parse(*v).value("state", std::string()) : std::string("absent");
}

TEST(RefinedTrajectory, AcceptsTheRangeInOneUndoableStep) {
  s4d::test::TempDir dir("refined");
  ProjectStore store(dir.path() / "p.s4dproj");
  UndoStack undo(store);
  const Trajectory given = straightLine(10);
  ASSERT_EQ(addTrajectoryReview(undo, checkWithFlags(given)), 3u);
  const std::size_t before = undo.index();

  const AcceptRefinedResult r = acceptRefinedPoses(undo, store, 0, 5);
  EXPECT_EQ(r.accepted, 2u);
  EXPECT_EQ(r.alreadyAccepted, 0u);
  EXPECT_EQ(undo.index(), before + 1);
  EXPECT_EQ(stateOf(store, ak::kTrajRefined, "2"), "accepted");
  EXPECT_EQ(stateOf(store, ak::kTrajRefined, "5"), "accepted");
  EXPECT_EQ(stateOf(store, ak::kTrajRefined, "8"), "proposed");
  EXPECT_EQ(stateOf(store, ak::kReviewItem, trajectoryReviewKey(2)), "done");
  EXPECT_EQ(stateOf(store, ak::kReviewItem, trajectoryReviewKey(8)), "open");

  // Only accepted frames move; times and frame ids stay the file's.
  const Trajectory refined = refinedTrajectory(given, store);
  ASSERT_EQ(refined.size(), given.size());
  for (std::size_t i = 0; i < given.size(); ++i) {
    const double dz = (i == 2 || i == 5) ? 0.3 : 0.0;
    EXPECT_NEAR(refined[i].translation.z(), 1.0 + dz, 1e-9) << i;
    EXPECT_NEAR(refined[i].translation.x(), double(i), 1e-9) << i;
    EXPECT_EQ(refined[i].time, given[i].time);
    EXPECT_EQ(refined[i].frameId, given[i].frameId);
    const double angle = Eigen::AngleAxisd(refined[i].rotation).angle() * 180 / M_PI;
    EXPECT_NEAR(angle, (i == 2 || i == 5) ? 10.0 : 0.0, 1e-6) << i;
  }

  // Accepting again changes nothing and pushes nothing.
  const AcceptRefinedResult again = acceptRefinedPoses(undo, store, 2, 2);
  EXPECT_EQ(again.accepted, 0u);
  EXPECT_EQ(again.alreadyAccepted, 1u);
  EXPECT_EQ(undo.index(), before + 1);

  ASSERT_TRUE(undo.undo());
  EXPECT_EQ(stateOf(store, ak::kTrajRefined, "2"), "proposed");
  EXPECT_EQ(stateOf(store, ak::kReviewItem, trajectoryReviewKey(5)), "open");
  EXPECT_NEAR(refinedTrajectory(given, store)[2].translation.z(), 1.0, 1e-12);
  ASSERT_TRUE(undo.redo());
  EXPECT_EQ(stateOf(store, ak::kTrajRefined, "5"), "accepted");
}

TEST(RefinedTrajectory, EmptyRangeAndNoProposalsPushNothing) {
  s4d::test::TempDir dir("refined_empty");
  ProjectStore store(dir.path() / "p.s4dproj");
  UndoStack undo(store);
  EXPECT_THROW(acceptRefinedPoses(undo, store, 5, 4), InvalidArgument);
  EXPECT_EQ(acceptRefinedPoses(undo, store, 0, 100).accepted, 0u);
  EXPECT_EQ(undo.index(), 0u);
  EXPECT_TRUE(readRefinedPoses(store).empty());
}

TEST(RefinedTrajectory, MalformedProposalIsAFormatErrorNamingTheProject) {
  s4d::test::TempDir dir("refined_bad");
  const auto file = dir.path() / "bad.s4dproj";
  ProjectStore store(file);
  UndoStack undo(store);
  store.put(ak::kTrajRefined, "3", R"({"pose": [0, 0, 0, 0, 0, 0], "state": "proposed"})");
  try {
    acceptRefinedPoses(undo, store, 0, 10);
    FAIL() << "a 6-number pose was accepted";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.s4dproj"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'3'"), std::string::npos) << e.what();
  }
  store.put(ak::kTrajRefined, "3", R"({"pose": [0, 0, 0, 0, 0, 0, 0], "state": "proposed"})");
  EXPECT_THROW(readRefinedPoses(store), FormatError);  // zero quaternion
  store.put(ak::kTrajRefined, "x3", R"({"pose": [0, 0, 0, 0, 0, 0, 1]})");
  store.erase(ak::kTrajRefined, "3");
  EXPECT_THROW(readRefinedPoses(store), FormatError);  // key is not a frame
  EXPECT_EQ(undo.index(), 0u);
}

TEST(RefinedTrajectory, ParsesFrameRanges) {
  EXPECT_EQ(parseFrameRange("3:17"), (std::pair<std::size_t, std::size_t>{3, 17}));
  EXPECT_EQ(parseFrameRange("0:0"), (std::pair<std::size_t, std::size_t>{0, 0}));
  for (const char* bad : {"", "3", "3:", ":4", "a:4", "5:4", "-1:3", "1:2:3"})
    EXPECT_THROW(parseFrameRange(bad), InvalidArgument) << bad;
}

}  // namespace
}  // namespace s4d::mapping
