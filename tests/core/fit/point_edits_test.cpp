// The project's human-point edits applied to the fit input, checked against the generator's
// true point indices (ground_truth/human_points.json) into the PCD frames.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/fit/fit_point_edits.h"
#include "core/synth/generator.h"
#include "cached_capture.h"
#include "test_support.h"

namespace s4d::fit {
namespace {
namespace fs = std::filesystem;

class PointEdits : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("fitedits");
    test::generateCaptureCached(synth::lightSynthOptions(6), dir_->path() / "seq");
    NullJobContext job;
    input_ = new FitInput(loadFitInput(dir_->path() / "seq", {}, job));
    truth_ = new nlohmann::json(
        nlohmann::json::parse(readFileText(dir_->path() / "seq/ground_truth/human_points.json")));
  }
  static void TearDownTestSuite() {
    delete input_;
    delete truth_;
    delete dir_;
  }
  static fs::path seq() { return dir_->path() / "seq"; }
  // The true PCD indices of the performer in LiDAR frame `id`.
  static std::vector<std::int64_t> trueIndices(std::int64_t id) {
    for (const auto& f : *truth_)
      if (f["frame_id"] == id) return f["indices"].get<std::vector<std::int64_t>>();
    return {};
  }
  static std::size_t row(std::int64_t id) {
    for (std::size_t i = 0; i < input_->frameIds.size(); ++i)
      if (input_->frameIds[i] == id) return i;
    return SIZE_MAX;
  }
  static test::TempDir* dir_;
  static FitInput* input_;
  static nlohmann::json* truth_;
};
test::TempDir* PointEdits::dir_ = nullptr;
FitInput* PointEdits::input_ = nullptr;
nlohmann::json* PointEdits::truth_ = nullptr;

TEST_F(PointEdits, RemovedAddedAndInvalidChangeTheFramesPoints) {
  const std::int64_t a = 10, b = 20;
  const auto idx = trueIndices(a);
  ASSERT_GT(idx.size(), 30u);
  ASSERT_EQ(input_->frames[row(a)].humanPoints.size(), idx.size());
  const auto loader = sequenceLidarFrameLoader(seq());
  const auto cloud = loader(a);
  // Remove the first 25 true points; a non-human PCD index removes nothing from the fit.
  std::vector<std::int64_t> removed(idx.begin(), idx.begin() + 25);
  std::int64_t other = 0;
  while (std::find(idx.begin(), idx.end(), other) != idx.end()) ++other;
  removed.push_back(other);
  FitInput in = *input_;
  const std::vector<HumanPointEdit> edits = {
      {a, nlohmann::json({{"removed", removed}, {"added", {{1.0, 2.0, 3.0}}}}).dump()},
      {b, R"({"invalid": true})"},
      {999999, R"({"invalid": true})"}};  // no such labelled frame: ignored
  const PointEditStats s = applyHumanPointEdits(in, edits, loader, "p.s4dproj");
  EXPECT_EQ(s.framesEdited, 2);
  EXPECT_EQ(s.framesInvalid, 1);
  EXPECT_EQ(s.pointsAdded, 1u);
  EXPECT_EQ(s.pointsRemoved, 25u + input_->frames[row(b)].humanPoints.size());
  const auto& pts = in.frames[row(a)].humanPoints;
  ASSERT_EQ(pts.size(), idx.size() - 25 + 1);
  EXPECT_EQ(pts.back(), Eigen::Vector3d(1, 2, 3));
  for (int k = 0; k < 25; ++k) {
    const Eigen::Vector3d gone = cloud->xyz[std::size_t(idx[k])].cast<double>();
    for (const auto& p : pts) EXPECT_GT((p - gone).norm(), 1e-4);
  }
  // The kept points are the remaining true ones, in order.
  for (std::size_t k = 25; k < idx.size(); ++k)
    EXPECT_LT((pts[k - 25] - cloud->xyz[std::size_t(idx[k])].cast<double>()).norm(), 1e-6);
  EXPECT_TRUE(in.frames[row(b)].humanPoints.empty());
  // Other frames are untouched.
  EXPECT_EQ(in.frames[row(a + 1)].humanPoints, input_->frames[row(a + 1)].humanPoints);
}

TEST_F(PointEdits, BadEditsAreFormatErrorsNamingTheProject) {
  const auto loader = sequenceLidarFrameLoader(seq());
  for (const std::string bad :
       {"{", "[1]", R"({"removed": 3})", R"({"removed": [-1]})", R"({"removed": [1.5]})",
        R"({"added": [[1, 2]]})", R"({"added": [[1, 2, "x"]]})", R"({"invalid": 1})",
        R"({"removed": [100000000]})"}) {
    FitInput in = *input_;
    try {
      applyHumanPointEdits(in, {{10, bad}}, loader, "edits.s4dproj");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find("edits.s4dproj"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("frame 10"), std::string::npos) << e.what();
    }
  }
  // A sequence without LiDAR frames cannot resolve removed indices.
  FitInput in = *input_;
  EXPECT_THROW(applyHumanPointEdits(in, {{10, R"({"removed": [1]})"}},
                                    sequenceLidarFrameLoader(dir_->path() / "nowhere"), "p"),
               FormatError);
}

}  // namespace
}  // namespace s4d::fit
