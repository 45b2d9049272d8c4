// Trajectory check: a capture whose trajectory is perturbed on a few frames (their points
// moved with it, as LiDAR odometry would place them) has those frames, and only those,
// flagged; the review items land in a project as one undoable step.

#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "core/formats/trajectory_io.h"
#include "core/mapping/map_input.h"
#include "core/mapping/trajectory_check.h"
#include "core/mapping/trajectory_review.h"
#include "core/pointcloud/pcd.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "synth_fixture.h"
#include "test_support.h"

namespace s4d::mapping {
namespace {

namespace fs = std::filesystem;

// Copies the light capture's LiDAR data and moves frames `bad` (pose and points) by `delta`.
fs::path perturbedSequence(const s4d::test::TempDir& dir, const std::set<std::size_t>& bad,
                           const Eigen::Isometry3d& delta) {
  const fs::path seq = dir.path() / "seq";
  fs::create_directories(seq);
  fs::copy(test::lightSequence() / "lidar_data", seq / "lidar_data", fs::copy_options::recursive);
  const fs::path trajFile = seq / "lidar_data" / "lidar_trajectory.txt";
  Trajectory traj = readSloperTrajectory(trajFile);
  const MapInput in = openSequenceMapInput(seq);
  for (std::size_t i : bad) {
    PointCloud cloud = *in.frames->frame(i);
    for (auto& p : cloud.xyz) p = (delta * p.cast<double>()).cast<float>();
    writePcd(in.frames->entry(i).path, cloud);
    const Eigen::Isometry3d moved = delta * traj[i].isometry();
    traj[i].translation = moved.translation();
    traj[i].rotation = Eigen::Quaterniond(moved.linear());
  }
  writeSloperTrajectory(trajFile, traj);
  return seq;
}

TEST(TrajectoryCheck, FlagsThePerturbedFramesOnly) {
  s4d::test::TempDir dir("trajcheck");
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  delta.linear() = Eigen::AngleAxisd(2.0 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  delta.translation() = Eigen::Vector3d(0.25, -0.15, 0.05);
  const std::set<std::size_t> bad = {40, 76};
  const fs::path seq = perturbedSequence(dir, bad, delta);
  const MapInput input = openSequenceMapInput(seq);
  TrajectoryCheckOptions o;
  o.stride = 4;
  o.endFrame = 100;  // frames 0, 4, ..., 96: enough map around both perturbed frames
  NullJobContext job;
  const TrajectoryCheckResult r = checkTrajectory(input, o, job);
  ASSERT_EQ(r.frames.size(), 25u);
  std::set<std::size_t> flagged;
  double worstGood = 0;
  for (const auto& f : r.frames) {
    if (f.flagged) flagged.insert(f.frame);
    if (!bad.count(f.frame)) worstGood = std::max(worstGood, f.translationError);
  }
  std::cout << "trajcheck: " << r.frames.size() << " frames in " << r.seconds
            << " s, worst unperturbed error " << worstGood << " m\n";
  EXPECT_EQ(flagged, bad);
  for (const auto& f : r.frames) {
    if (!bad.count(f.frame)) continue;
    // The registered pose undoes the perturbation: it is the true pose.
    const Eigen::Isometry3d truth = delta.inverse() * f.given;
    EXPECT_LT((f.registered.translation() - truth.translation()).norm(), 0.05);
    EXPECT_NEAR(f.translationError, (f.given.translation() - truth.translation()).norm(), 0.05);
  }

  // Into a project: one undo step adds both review items and refined poses; undo removes them.
  ProjectStore store(dir / "p.s4dproj");
  UndoStack undo(store);
  EXPECT_EQ(addTrajectoryReview(undo, r), bad.size());
  EXPECT_EQ(undo.count(), 1u);
  EXPECT_EQ(store.list(annotation_kinds::kReviewItem, "trajcheck/").size(), bad.size());
  EXPECT_EQ(store.list(annotation_kinds::kTrajRefined).size(), bad.size());
  EXPECT_TRUE(store.get(annotation_kinds::kReviewItem, trajectoryReviewKey(40)).has_value());
  ASSERT_TRUE(undo.undo());
  EXPECT_TRUE(store.list(annotation_kinds::kReviewItem, "trajcheck/").empty());
  EXPECT_TRUE(store.list(annotation_kinds::kTrajRefined).empty());
}

TEST(TrajectoryCheck, OptionsAreChecked) {
  TrajectoryCheckOptions o;
  EXPECT_NO_THROW(o.check());
  o.stride = 0;
  EXPECT_THROW(o.check(), InvalidArgument);
  o = {};
  o.translationThreshold = -1;
  EXPECT_THROW(o.check(), InvalidArgument);
}

}  // namespace
}  // namespace s4d::mapping
