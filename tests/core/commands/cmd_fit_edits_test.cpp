// `fit --project` applies the project's human.points edits: an edit changes the fit's input
// (points gone from the data term) and marks the fits stored before it as stale.
// `fit --refine-camera` refines the camera per video frame and stores it in fit.result.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include <Eigen/Geometry>

#include <nlohmann/json.hpp>

#include "cached_capture.h"
#include "core/commands/command.h"
#include "core/labels/labels.h"
#include "core/pipeline/fit_records.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/sequence/sequence_layout.h"
#include "core/synth/generator.h"
#include "test_support.h"
#include "tests/core/commands/command_runner.h"

namespace s4d::cli {
namespace {
namespace fs = std::filesystem;

class CmdFitProject : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("cmdfitedits");
    test::generateCaptureCached(synth::lightSynthOptions(6), dir_->path() / "seq");
  }
  static void TearDownTestSuite() { delete dir_; }
  static test::TempDir* dir_;
};
test::TempDir* CmdFitProject::dir_ = nullptr;

TEST_F(CmdFitProject, PointEditsChangeTheFitAndMarkItStale) {
  const test::TempDir& dir = *dir_;
  const std::string seq = (dir.path() / "seq").string();
  const fs::path project = dir.path() / "p.s4dproj";
  const std::string key = pipeline::fitRecordKey("joint", 10, 29);
  std::string out, err;
  ASSERT_EQ(
      runNamedCommand("fit", {seq, "--segment", "10:29", "--project", project.string(), "--json"},
                      out, err),
      kExitOk)
      << err;
  auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["point_edits"]["frames"], 0);
  std::vector<double> rmsBefore;
  {
    ProjectStore store(project);
    const auto s = pipeline::readFitSummaries(store);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_EQ(s[0].fingerprint, pipeline::fitInputFingerprint(seq, &store));
    rmsBefore = s[0].frameDataRms;
    for (const double v : rmsBefore) EXPECT_TRUE(std::isfinite(v));
    // The annotator marks frames 14..17 invalid: the stored fit is stale now.
    for (int f = 14; f <= 17; ++f)
      store.putFrameItem(annotation_kinds::kHumanPointEdit, 0, f, R"({"invalid": true})");
    EXPECT_NE(s[0].fingerprint, pipeline::fitInputFingerprint(seq, &store));
  }
  ASSERT_EQ(
      runNamedCommand("fit", {seq, "--segment", "10:29", "--project", project.string(), "--json"},
                      out, err),
      kExitOk)
      << err;
  j = nlohmann::json::parse(out);
  EXPECT_EQ(j["point_edits"]["frames"], 4);
  EXPECT_EQ(j["point_edits"]["invalid_frames"], 4);
  EXPECT_GT(j["point_edits"]["points_removed"].get<int>(), 40);
  ProjectStore store(project);
  const auto s = pipeline::readFitSummaries(store);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].fingerprint, pipeline::fitInputFingerprint(seq, &store));  // fresh again
  ASSERT_EQ(s[0].frameDataRms.size(), 20u);
  for (int i = 0; i < 20; ++i) {
    const bool edited = i + 10 >= 14 && i + 10 <= 17;
    EXPECT_EQ(std::isfinite(s[0].frameDataRms[i]), !edited) << "frame " << i + 10;
  }
  // A broken edit is bad input naming the project.
  store.putFrameItem(annotation_kinds::kHumanPointEdit, 0, 12, R"({"removed": "all"})");
  EXPECT_EQ(
      runNamedCommand("fit", {seq, "--segment", "10:29", "--project", project.string()}, out, err),
      kExitBadInput);
  EXPECT_NE(err.find("p.s4dproj"), std::string::npos) << err;
}

TEST_F(CmdFitProject, RefineCameraLowersTheKeypointErrorAndIsStored) {
  const std::string seq = (dir_->path() / "seq").string();
  const fs::path project = dir_->path() / "cam.s4dproj";
  {
    // The project's lidar2cam is the dataset's turned by 1 degree and moved by 2 cm.
    const auto lab = labels::readLabels(discoverSequence(seq).labels);
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.linear() =
        Eigen::AngleAxisd(M_PI / 180, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
    p.translation() = Eigen::Vector3d(0.02, 0, 0.01);
    const Eigen::Matrix4d m = p.matrix() * lab.rgbInfo->lidarToCamera;
    nlohmann::json flat = nlohmann::json::array();
    for (int k = 0; k < 16; ++k) flat.push_back(m(k / 4, k % 4));
    ProjectStore store(project);
    store.put(annotation_kinds::kExtrinsics, "lidar2cam", nlohmann::json{{"matrix", flat}}.dump());
  }
  std::string out, err;
  ASSERT_EQ(runNamedCommand("fit",
                            {seq, "--segment", "5:44", "--refine-camera", "--project",
                             project.string(), "--json"},
                            out, err),
            kExitOk)
      << err;
  const auto j = nlohmann::json::parse(out);
  ASSERT_EQ(j["segments"].size(), 1u);
  const auto& c = j["segments"][0]["camera"];
  std::cout << "camera refinement 5:44: " << c.dump() << "\n";
  EXPECT_GE(c["video_frames"].get<int>(), 30);  // the label file's RGB frames in 5..44
  EXPECT_GT(c["refined_frames"].get<int>(), 20);
  // Against the detector's noisy keypoints, from a calibration 1 degree off.
  EXPECT_LT(c["keypoint_rms_px_after"].get<double>(),
            0.8 * c["keypoint_rms_px_before"].get<double>());
  ProjectStore store(project);
  const auto r = nlohmann::json::parse(
      *store.get(annotation_kinds::kFitResult, pipeline::fitRecordKey("joint", 5, 44)));
  ASSERT_TRUE(r.contains("camera"));
  EXPECT_EQ(r["camera"]["video_frames"].size(), c["video_frames"].get<std::size_t>());
  EXPECT_EQ(r["camera"]["cam_pose"].size(), r["camera"]["video_frames"].size());
  EXPECT_EQ(r["camera"]["cam_pose"][0].size(), 16u);
}

}  // namespace
}  // namespace s4d::cli
