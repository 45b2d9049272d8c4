// Fit records in the project: a failed solve is stored as failed with its reason, listed as
// such, never accepted (one at a time or over a range), and a range decision is one undo step.

#include <gtest/gtest.h>

#include "core/base/error.h"
#include "core/base/job.h"
#include "core/fit/fit_input.h"
#include "core/fit/segment_fitter.h"
#include "core/pipeline/fit_records.h"
#include "core/pipeline/fit_run.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "test_support.h"

namespace s4d::pipeline {
namespace {

fit::FitInput inputOf(int frames) {
  fit::FitInput in;
  in.frames.resize(std::size_t(frames));
  return in;
}

fit::FitResult segment(int first, int last, const std::string& failure = {}) {
  fit::FitResult r;
  r.first = first;
  r.last = last;
  r.failure = failure;
  r.termination = failure.empty() ? "CONVERGENCE" : "FAILURE";
  r.initial.prior = 2;
  r.final.prior = failure.empty() ? 1 : 2;
  return r;
}

void storeSegments(ProjectStore& store, const std::vector<fit::FitResult>& segments, int frames) {
  const std::vector<SmplPose> poses(std::size_t(frames), SmplPose{});
  const std::vector<Eigen::Vector3d> trans(std::size_t(frames), Eigen::Vector3d::Zero());
  UndoStack undo(store);
  for (const auto& s : segments)
    undo.push(
        storeFitRecordCommand(makeFitRecord(s, poses, trans, 0, inputOf(frames), "joint", "x")));
}

TEST(FitRecords, AFailedSolveIsStoredAsFailedWithItsReason) {
  test::TempDir dir("fitrec-failed");
  ProjectStore store(dir.path() / "p.s4dproj");
  storeSegments(
      store, {segment(0, 9), segment(10, 19, "round 1: Residual and Jacobian evaluation failed.")},
      20);
  const auto fits = readFitSummaries(store);
  ASSERT_EQ(fits.size(), 2u);
  EXPECT_EQ(fits[0].state, "pending");
  EXPECT_TRUE(fits[0].failure.empty());
  EXPECT_EQ(fits[1].state, "failed");
  EXPECT_EQ(fits[1].failure, "round 1: Residual and Jacobian evaluation failed.");
  try {
    setFitStateCommand(store, fits[1].key, "accepted");
    FAIL() << "a failed fit was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("Jacobian"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(setFitStateCommand(store, fits[1].key, "rejected"));
}

TEST(FitRecords, ARangeDecisionSkipsFailedFitsAndIsOneUndoStep) {
  test::TempDir dir("fitrec-range");
  ProjectStore store(dir.path() / "p.s4dproj");
  storeSegments(store, {segment(0, 9), segment(10, 19, "did not converge"), segment(20, 29)}, 40);
  UndoStack undo(store);
  const std::size_t before = undo.count();
  FitDecision d = decideFitsCommand(store, 0, 29, "accepted");
  ASSERT_TRUE(d.command);
  EXPECT_EQ(d.keys, (std::vector<std::string>{"joint_0_9", "joint_20_29"}));
  EXPECT_EQ(d.skippedFailed, std::vector<std::string>{"joint_10_19"});
  undo.push(std::move(d.command));
  EXPECT_EQ(undo.count(), before + 1);
  auto fits = readFitSummaries(store);
  EXPECT_EQ(fits[0].state, "accepted");
  EXPECT_EQ(fits[1].state, "failed");
  EXPECT_EQ(fits[2].state, "accepted");
  // A range that holds only part of a segment leaves it alone; nothing to change: no command.
  EXPECT_TRUE(decideFitsCommand(store, 5, 15, "rejected").keys.empty());
  EXPECT_FALSE(decideFitsCommand(store, 0, 29, "accepted").command);
  ASSERT_TRUE(undo.undo());
  fits = readFitSummaries(store);
  EXPECT_EQ(fits[0].state, "pending");
  EXPECT_EQ(fits[2].state, "pending");
  EXPECT_THROW(decideFitsCommand(store, 0, 29, "done"), InvalidArgument);
}

// The timeline's segments lane reads them: a segment with its fit's state, a segment not
// fitted yet (state ""), and unreadable values skipped.
TEST(FitRecords, StoredSegmentsCarryTheirFitsState) {
  test::TempDir dir("segments");
  ProjectStore store(dir / "p.s4dproj");
  storeSegments(store, {segment(40, 59), segment(0, 19, "non-finite residual")}, 60);
  store.put("fit.segment", "manual", R"({"first": 20, "last": 30, "label": "walk"})");
  store.put("fit.segment", "backwards", R"({"first": 9, "last": 3})");
  store.put("fit.segment", "text", R"({"first": "a", "last": 3})");
  const auto s = readStoredSegments(store);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].first, 0);
  EXPECT_EQ(s[0].state, "failed");
  EXPECT_EQ(s[1].key, "manual");
  EXPECT_EQ(s[1].label, "walk");
  EXPECT_EQ(s[1].state, "");
  EXPECT_EQ(s[2].last, 59);
  EXPECT_EQ(s[2].state, "pending");
  EXPECT_EQ(s[2].label, "joint fit");
}

TEST(FitRun, RefusesARangeOutsideTheInputAndAnUnknownMethod) {
  const fit::FitInput in = inputOf(10);
  NullJobContext job;
  FitRunRequest r;
  r.first = 5;
  r.last = 10;
  EXPECT_THROW(runFit(in, r, job), InvalidArgument);
  r.first = 6;
  r.last = 5;
  EXPECT_THROW(runFit(in, r, job), InvalidArgument);
  r.first = 0;
  r.last = 9;
  r.method = "magic";
  EXPECT_THROW(runFit(in, r, job), InvalidArgument);
}

}  // namespace
}  // namespace s4d::pipeline
