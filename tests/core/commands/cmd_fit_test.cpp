// The `fit` headless command on a generated sequence (errors against its ground truth, the
// npz written read back by numpy, the project records) and on bad input.

#include <gtest/gtest.h>

#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cached_capture.h"
#include "core/commands/command.h"
#include "core/pipeline/fit_records.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "test_support.h"
#include "tests/core/commands/command_runner.h"

namespace s4d::cli {
namespace {
namespace fs = std::filesystem;

int run(const std::vector<std::string>& args, std::string& out, std::string& err) {
  return runNamedCommand("fit", args, out, err);
}

class CmdFit : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("cmdfit");
    test::generateCaptureCached(synth::lightSynthOptions(6), dir_->path() / "seq");
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string seq() { return (dir_->path() / "seq").string(); }
  static fs::path path(const std::string& name) { return dir_->path() / name; }
  static test::TempDir* dir_;
};
test::TempDir* CmdFit::dir_ = nullptr;

TEST_F(CmdFit, JsonReportOfOneSegmentWithTruth) {
  std::string out, err;
  ASSERT_EQ(run({seq(), "--segment", "10:49", "--json"}, out, err), kExitOk) << err;
  const auto j = nlohmann::json::parse(out);
  std::cout << "fit 10:49: " << j["ground_truth"].dump() << " in " << j["seconds"] << " s\n";
  EXPECT_EQ(j["method"], "joint");
  EXPECT_EQ(j["first"], 10);
  EXPECT_EQ(j["last"], 49);
  ASSERT_EQ(j["segments"].size(), 1u);  // 40 frames < k = 100
  const auto& s = j["segments"][0];
  for (const char* key : {"first", "last", "seconds", "iterations", "initial", "final"})
    EXPECT_TRUE(s.contains(key)) << key;
  for (const char* key :
       {"mesh_to_points", "contact", "foot_slide", "prior", "smooth_joints", "pose_prior", "total"})
    EXPECT_TRUE(s["final"].contains(key)) << key;
  EXPECT_LT(s["final"]["total"].get<double>(), s["initial"]["total"].get<double>());
  const auto& g = j["ground_truth"];
  EXPECT_LT(g["fit"]["g_mpjpe_mm"].get<double>(), 0.5 * g["imu"]["g_mpjpe_mm"].get<double>());
}

TEST_F(CmdFit, KSplitsIntoSegmentsAndOutIsReadByNumpy) {
  std::string out, err;
  const fs::path npz = path("fit_k.npz");
  ASSERT_EQ(
      run({seq(), "--segment", "0:79", "--k", "40", "--json", "--out", npz.string()}, out, err),
      kExitOk)
      << err;
  const auto j = nlohmann::json::parse(out);
  // k = 40 with the default overlap of 10: 0..39, then 30..69 whose short tail (70..79,
  // under k / 2) joins it: 30..79.
  ASSERT_EQ(j["segments"].size(), 2u);
  EXPECT_EQ(j["segments"][1]["first"], 30);
  EXPECT_EQ(j["segments"][1]["last"], 79);
  if (!test::pythonWithNumpyAvailable()) GTEST_SKIP() << "no numpy";
  const auto py = test::runPython(
      "import numpy as np\n"
      "d = np.load('" +
      npz.string() +
      "')\n"
      "assert d['poses'].shape == (80, 72), d['poses'].shape\n"
      "assert d['trans'].shape == (80, 3)\n"
      "assert list(d['frames'][:2]) == [0, 1], d['frames'][:2]\n"
      "assert np.isfinite(d['poses']).all() and np.isfinite(d['trans']).all()\n"
      "print('ok')\n");
  EXPECT_EQ(py.exitCode, 0) << py.output;
}

TEST_F(CmdFit, PresetSetsOptionsAndKOverridesIt) {
  const fs::path preset = path("preset.json");
  std::ofstream(preset) << R"({"segment_frames": 20, "overlap_frames": 4, "iterations": 5,
                              "outer_rounds": 1, "pose_mode": 0})";
  std::string out, err;
  ASSERT_EQ(run({seq(), "--segment", "0:39", "--preset", preset.string(), "--json"}, out, err),
            kExitOk)
      << err;
  auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["segments"].size(), 2u);  // 0..19, 16..39 (tail of 4 joins)
  for (const auto& s : j["segments"]) {
    EXPECT_LE(s["iterations"].get<int>(), 5 + 1);  // one round of at most 5 (+ the initial)
    EXPECT_EQ(s["final"]["pose_prior"].get<double>(), 0.0);  // root only: no pose blocks
  }
  ASSERT_EQ(run({seq(), "--segment", "0:39", "--preset", preset.string(), "--k", "40", "--json"},
                out, err),
            kExitOk)
      << err;
  j = nlohmann::json::parse(out);
  EXPECT_EQ(j["segments"].size(), 1u);
}

TEST_F(CmdFit, ProjectStoresPendingResultAndMotionUndoably) {
  const fs::path project = path("fit.s4dproj");
  std::string out, err;
  ASSERT_EQ(run({seq(), "--segment", "20:44", "--project", project.string()}, out, err), kExitOk)
      << err;
  EXPECT_NE(out.find("vs ground truth"), std::string::npos) << out;
  ProjectStore store(project);
  const std::string key = pipeline::fitRecordKey("joint", 20, 44);
  const auto result = store.get(annotation_kinds::kFitResult, key);
  ASSERT_TRUE(result);
  const auto r = nlohmann::json::parse(*result);
  EXPECT_EQ(r["state"], "pending");
  EXPECT_EQ(r["input"], pipeline::fitInputFingerprint(seq(), &store));
  EXPECT_EQ(r["metrics"]["frame_data_rms"].size(), 25u);
  const auto motion = pipeline::readFitMotion(store, key);
  ASSERT_TRUE(motion);
  EXPECT_EQ(motion->poses.size(), 25u);
  EXPECT_EQ(motion->first, 20);
  const auto summaries = pipeline::readFitSummaries(store);
  ASSERT_EQ(summaries.size(), 1u);
  EXPECT_EQ(summaries[0].first, 20);
  EXPECT_EQ(summaries[0].last, 44);
  EXPECT_EQ(summaries[0].state, "pending");
  // Accepting is undoable, and so is the stored fit itself (the command's undo stack).
  UndoStack undo(store);
  undo.push(pipeline::setFitStateCommand(store, key, "accepted"));
  EXPECT_EQ(pipeline::readFitSummaries(store)[0].state, "accepted");
  ASSERT_TRUE(undo.undo());
  EXPECT_EQ(pipeline::readFitSummaries(store)[0].state, "pending");
  ASSERT_TRUE(undo.undo());
  EXPECT_FALSE(store.get(annotation_kinds::kFitResult, key));
  EXPECT_FALSE(store.get(annotation_kinds::kFitMotion, key));
  EXPECT_THROW(pipeline::setFitStateCommand(store, key, "accepted"), InvalidArgument);
}

TEST_F(CmdFit, AcceptTakesTheConvergedSegmentsAndEvalThenReadsThem) {
  const fs::path project = path("accept.s4dproj");
  std::string out, err;
  ASSERT_EQ(runNamedCommand(
                "fit", {seq(), "--k", "60", "--project", project.string(), "--accept", "--json"},
                out, err),
            kExitOk)
      << err;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["project"], project.string());
  EXPECT_EQ(j["failed_segments"], 0);
  ASSERT_GE(j["segments"].size(), 2u);
  for (const auto& s : j["segments"]) {
    EXPECT_EQ(s["state"], "converged") << s.dump();
    EXPECT_TRUE(s.value("accepted", false)) << s.dump();
  }
  {
    ProjectStore store(project);
    for (const auto& s : pipeline::readFitSummaries(store)) EXPECT_EQ(s.state, "accepted");
    // Each accept is its own undo step after its fit: the last one undone leaves it pending.
    UndoStack undo(store);
    EXPECT_EQ(undo.count(), 2 * j["segments"].size());
    ASSERT_TRUE(undo.undo());
    EXPECT_EQ(pipeline::readFitSummaries(store).back().state, "pending");
    ASSERT_TRUE(undo.redo());
  }
  // eval --project now reads the accepted fit: its G-MPJPE is the fit's, not the IMU's.
  ASSERT_EQ(
      runNamedCommand(
          "eval", {seq(), "--project", project.string(), "--reference", "ground_truth", "--json"},
          out, err),
      kExitOk)
      << err;
  const double evalGlobal = nlohmann::json::parse(out)["g_mpjpe"].get<double>();
  const double fitGlobal = j["ground_truth"]["fit"]["g_mpjpe_mm"].get<double>();
  const double imuGlobal = j["ground_truth"]["imu"]["g_mpjpe_mm"].get<double>();
  EXPECT_NEAR(evalGlobal, fitGlobal, 0.5);
  EXPECT_LT(evalGlobal, 0.5 * imuGlobal);
  EXPECT_EQ(run({seq(), "--accept"}, out, err), kExitUsage);  // --accept needs --project
}

TEST_F(CmdFit, FingerprintChangesWithCalibration) {
  ProjectStore store(path("fp.s4dproj"));
  const std::string before = pipeline::fitInputFingerprint(seq(), &store);
  EXPECT_EQ(before, pipeline::fitInputFingerprint(seq(), &store));
  store.put(annotation_kinds::kExtrinsics, "lidar2cam",
            R"({"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]})");
  EXPECT_NE(before, pipeline::fitInputFingerprint(seq(), &store));
}

TEST_F(CmdFit, BadSegmentsAreUsageErrors) {
  std::string out, err;
  for (const std::string bad : {"5", "a:b", "30:10", "0:120", "-1:5"}) {
    EXPECT_EQ(run({seq(), "--segment", bad}, out, err), kExitUsage) << bad;
    EXPECT_NE(err.find("--segment"), std::string::npos) << bad << ": " << err;
  }
  EXPECT_EQ(run({seq(), "--k", "2"}, out, err), kExitUsage) << err;
  EXPECT_EQ(run({seq(), "--method", "magic"}, out, err), kExitUsage) << err;
  EXPECT_EQ(run({}, out, err), kExitUsage);
}

TEST_F(CmdFit, MissingOrBrokenInputIsBadInputNamingTheFile) {
  std::string out, err;
  test::TempDir empty("cmdfitempty");
  EXPECT_EQ(run({empty.path().string()}, out, err), kExitBadInput);
  EXPECT_NE(err.find("labels.pkl"), std::string::npos) << err;
  // A truncated label file (the human points live in it).
  test::TempDir broken("cmdfitbroken");
  std::ofstream(broken / "seqb_labels.pkl", std::ios::binary) << "\x80\x04\x95garbage";
  EXPECT_EQ(run({broken.path().string()}, out, err), kExitBadInput);
  EXPECT_NE(err.find("seqb_labels.pkl"), std::string::npos) << err;
  // A preset that lies about its types or names unknown keys.
  const fs::path preset = path("bad_preset.json");
  std::ofstream(preset) << R"({"segment_frames": "many"})";
  EXPECT_EQ(run({seq(), "--preset", preset.string()}, out, err), kExitBadInput);
  EXPECT_NE(err.find("bad_preset.json"), std::string::npos) << err;
  std::ofstream(preset) << R"({"w_magic": 1})";
  EXPECT_EQ(run({seq(), "--preset", preset.string()}, out, err), kExitBadInput);
  EXPECT_NE(err.find("w_magic"), std::string::npos) << err;
  EXPECT_EQ(run({seq(), "--preset", path("no_such.json").string()}, out, err), kExitBadInput);
}

}  // namespace
}  // namespace s4d::cli
