// The sequence segmenter on generated captures, scored against the generator's true point
// indices (ground_truth/human_points.json); the file format and the per-frame edits.
#include "core/points/sequence_human_segmenter.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include <gtest/gtest.h>

#include "cached_capture.h"
#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/labels/labels.h"
#include "core/pointcloud/lidar_frame_folder.h"
#include "core/points/human_point_edits.h"
#include "core/points/human_points_metrics.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "test_support.h"

namespace s4d::points {
namespace {
namespace fs = std::filesystem;

struct Capture {
  fs::path dir;
  SequenceSegmentation result;
  std::vector<HumanPointsFrame> truth;
  HumanPointsScore score;
  double seconds = 0;
};

Capture segmentCapture(const synth::SynthOptions& o, const fs::path& dir) {
  test::generateCaptureCached(o, dir);
  NullJobContext job;
  Capture c;
  c.dir = dir;
  const LidarFrameFolder folder(dir / "lidar_data" / "lidar_frames_rot");
  const labels::Labels L = labels::readLabels(dir / (o.sequenceName + "_labels.pkl"));
  const auto start = std::chrono::steady_clock::now();
  c.result = segmentSequence(folder.paths(), guideFromLabels(L, folder.size()), {}, job);
  c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  c.truth = readHumanPoints(dir / "ground_truth" / "human_points.json");
  c.score = scoreHumanPoints(c.result.asFileFrames(), c.truth);
  return c;
}

void print(const char* tag, const Capture& c) {
  std::size_t truthFrames = 0;
  for (const auto& t : c.truth) truthFrames += !t.indices.empty();
  std::printf(
      "%s: %zu frames (%zu with true points), %zu valid, precision %.4f recall %.4f "
      "(tp %zu fp %zu fn %zu), %.2f ms/frame\n",
      tag, c.result.frames.size(), truthFrames, c.result.validFrames, c.score.precision,
      c.score.recall, c.score.truePositives, c.score.falsePositives, c.score.falseNegatives,
      1000 * c.seconds / std::max<std::size_t>(1, c.result.frames.size()));
  if (std::getenv("S4D_SEGMENT_VERBOSE")) {  // one line per frame, for tuning by hand
    for (std::size_t i = 0; i < c.result.frames.size(); ++i) {
      const SegmentedFrame& f = c.result.frames[i];
      const HumanPointsFrameScore& s = c.score.perFrame[i];
      std::printf(
          "  %3zu %-8s pred (%6.2f %6.2f %5.2f) got (%6.2f %6.2f %5.2f) ground %5.2f %s tp %3zu "
          "fp %3zu fn %3zu crop %zu clusters %zu %s\n",
          i, predictionSourceName(f.source), f.predicted.x(), f.predicted.y(), f.predicted.z(),
          f.segment.centroid.x(), f.segment.centroid.y(), f.segment.centroid.z(),
          f.segment.groundHeight.value_or(NAN), f.segment.valid ? "ok " : "BAD", s.truePositives,
          s.falsePositives, s.falseNegatives, f.segment.croppedPoints, f.segment.clusters,
          f.segment.reason.c_str());
    }
  }
  for (const auto& w : worstFrames(c.score, 3))
    std::printf("  worst frame %lld: precision %.3f recall %.3f (tp %zu fp %zu fn %zu) %s\n",
                (long long)w.frameId, w.precision, w.recall, w.truePositives, w.falsePositives,
                w.falseNegatives, c.result.frames[w.frameId].segment.reason.c_str());
}

class GeneratedSequence : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = std::make_unique<test::TempDir>("segment");
    capture_ = std::make_unique<Capture>(
        segmentCapture(synth::lightSynthOptions(6), tmp_->path() / "seq001_synth"));
    print("seed 1, 6 s light", *capture_);
  }
  static void TearDownTestSuite() {
    capture_.reset();
    tmp_.reset();
  }
  static std::unique_ptr<test::TempDir> tmp_;
  static std::unique_ptr<Capture> capture_;
};
std::unique_ptr<test::TempDir> GeneratedSequence::tmp_;
std::unique_ptr<Capture> GeneratedSequence::capture_;

TEST_F(GeneratedSequence, PrecisionAndRecallAgainstTheTruePoints) {
  const Capture& c = *capture_;
  ASSERT_EQ(c.result.frames.size(), c.truth.size());
  EXPECT_EQ(c.score.frames, c.truth.size());
  EXPECT_GE(c.score.precision, 0.9);
  EXPECT_GE(c.score.recall, 0.9);
  EXPECT_GE(c.result.validFrames, c.result.frames.size() * 9 / 10);
  for (std::size_t i = 0; i < c.result.frames.size(); ++i) {
    EXPECT_EQ(c.result.frames[i].pcd, c.truth[i].pcd);
    EXPECT_EQ(c.result.frames[i].frameId, std::int64_t(i));
  }
}

TEST_F(GeneratedSequence, FileRoundTripAndTheGeneratorsFileLoads) {
  const auto frames = capture_->result.asFileFrames();
  const fs::path path = humanPointsPath(capture_->dir);
  EXPECT_EQ(path.filename(), "seq001_synth_human_points.json");
  writeHumanPoints(path, frames);
  const auto back = readHumanPoints(path);
  ASSERT_EQ(back.size(), frames.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].frameId, frames[i].frameId);
    EXPECT_EQ(back[i].pcd, frames[i].pcd);
    EXPECT_EQ(back[i].indices, frames[i].indices);
    EXPECT_EQ(back[i].valid, frames[i].valid);
    EXPECT_EQ(back[i].reason, frames[i].reason);
  }
  // The generator's truth has no "valid": every frame reads as valid, and scores perfectly.
  for (const auto& t : capture_->truth) EXPECT_TRUE(t.valid);
  const HumanPointsScore self = scoreHumanPoints(capture_->truth, capture_->truth);
  EXPECT_EQ(self.precision, 1.0);
  EXPECT_EQ(self.recall, 1.0);
  EXPECT_EQ(self.falsePositives + self.falseNegatives, 0u);
}

TEST_F(GeneratedSequence, PythonReadsTheFile) {
  if (!test::pythonWithNumpyAvailable()) GTEST_SKIP() << "no python3 with numpy";
  const fs::path path = capture_->dir / "for_python.json";
  writeHumanPoints(path, capture_->result.asFileFrames());
  std::size_t total = 0, valid = 0;
  for (const auto& f : capture_->result.frames)
    total += f.segment.indices.size(), valid += f.segment.valid;
  const auto r = test::runPython("import json\nd = json.load(open('" + path.string() +
                                 "'))\nprint(len(d), sum(len(e['indices']) for e in d), "
                                 "sum(e['valid'] for e in d))\n");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_EQ(r.output, std::to_string(capture_->result.frames.size()) + " " + std::to_string(total) +
                          " " + std::to_string(valid) + "\n");
}

// A frame without a file (a gap) is left out and listed; every other frame keeps its id and
// its truth, so the score does not move.
TEST_F(GeneratedSequence, AGapLeavesTheOtherFramesAligned) {
  const LidarFrameFolder folder(capture_->dir / "lidar_data" / "lidar_frames_rot");
  const labels::Labels L = labels::readLabels(
      capture_->dir / (synth::lightSynthOptions(6).sequenceName + "_labels.pkl"));
  std::vector<fs::path> paths = folder.paths();
  const std::size_t hole = paths.size() / 2;
  paths[hole].clear();
  NullJobContext job;
  const SequenceSegmentation r = segmentSequence(paths, guideFromLabels(L, paths.size()), {}, job);
  ASSERT_EQ(r.gaps, std::vector<std::int64_t>{std::int64_t(hole)});
  ASSERT_EQ(r.frames.size(), paths.size() - 1);
  EXPECT_EQ(r.frames[hole - 1].frameId, std::int64_t(hole - 1));
  EXPECT_EQ(r.frames[hole].frameId, std::int64_t(hole + 1));
  EXPECT_EQ(r.frames[hole].pcd, folder.entry(hole + 1).path.filename().string());
  const HumanPointsScore s = scoreHumanPoints(r.asFileFrames(), capture_->truth);
  EXPECT_GT(s.precision, capture_->score.precision - 0.01);
  EXPECT_GT(s.recall, capture_->score.recall - 0.01);
}

TEST_F(GeneratedSequence, CancelStopsTheRun) {
  const LidarFrameFolder folder(capture_->dir / "lidar_data" / "lidar_frames_rot");
  CancellableJobContext job;
  job.cancel();
  EXPECT_THROW(segmentSequence(folder.paths(), {}, {}, job), Cancelled);
}

TEST_F(GeneratedSequence, WithoutImuOnlyAnInitialPositionStartsTheTrack) {
  const LidarFrameFolder folder(capture_->dir / "lidar_data" / "lidar_frames_rot");
  NullJobContext job;
  SequenceSegmentationOptions o;
  o.lastFrame = 9;
  const SequenceSegmentation none = segmentSequence(folder.paths(), {}, o, job);
  ASSERT_EQ(none.frames.size(), 10u);
  EXPECT_EQ(none.validFrames, 0u);
  EXPECT_NE(none.frames[0].segment.reason.find("no prediction"), std::string::npos);
  // Started at the true centroid of frame 0, the track holds without IMU or sensor positions.
  o.initialPosition = capture_->result.frames[0].segment.centroid;
  const SequenceSegmentation held = segmentSequence(folder.paths(), {}, o, job);
  EXPECT_EQ(held.frames[0].source, PredictionSource::Initial);
  EXPECT_EQ(held.frames[5].source, PredictionSource::Tracked);
  EXPECT_GE(held.validFrames, 8u);
}

TEST(HumanPointsFile, BadFilesNameTheFileAndTheProblem) {
  test::TempDir tmp("hpbad");
  auto expectBad = [&](const std::string& text, const std::string& problem) {
    const fs::path p = tmp / "bad.json";
    writeFileAtomic(p, text);
    try {
      readHumanPoints(p);
      ADD_FAILURE() << "no error for " << text;
    } catch (const FormatError& e) {
      EXPECT_EQ(e.file(), p.string());
      EXPECT_NE(e.problem().find(problem), std::string::npos) << e.what();
    }
  };
  expectBad("[{\"frame_id\": 0, \"indices\": [1, 2", "not valid JSON");  // truncated
  expectBad("{\"frame_id\": 0}", "array of frames");
  expectBad("[{\"indices\": []}]", "frame_id");
  expectBad("[{\"frame_id\": -1, \"indices\": []}]", "frame_id");
  expectBad("[{\"frame_id\": 0, \"indices\": 5}]", "indices");
  expectBad("[{\"frame_id\": 0, \"indices\": [1, -2]}]", "index");
  expectBad("[{\"frame_id\": 0, \"indices\": [1.5]}]", "index");
  expectBad("[{\"frame_id\": 0, \"indices\": [], \"valid\": \"yes\"}]", "valid");
  expectBad("[{\"frame_id\": 0, \"indices\": [], \"added\": [[1, 2]]}]", "added");
  expectBad("[{\"frame_id\": 0, \"indices\": [], \"added\": [[1, 2, NaN]]}]", "JSON");
  expectBad("[3]", "entry 0");
  EXPECT_THROW(readHumanPoints(tmp / "missing.json"), FormatError);
}

TEST(HumanPointEdits, RemovedAddedAndInvalid) {
  HumanSegment s;
  s.indices = {1, 4, 7, 9};
  s.valid = true;
  const HumanSegment e =
      applyHumanPointEdits(s, R"({"removed": [4, 9, 100], "added": [[1, 2, 3]], "note": 1})");
  EXPECT_EQ(e.indices, (std::vector<std::uint32_t>{1, 7}));
  ASSERT_EQ(e.added.size(), 1u);
  EXPECT_EQ(e.added[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_TRUE(e.valid);
  const HumanSegment inv = applyHumanPointEdits(s, R"({"invalid": true})");
  EXPECT_FALSE(inv.valid);
  EXPECT_EQ(inv.indices, s.indices);
  EXPECT_NE(inv.reason.find("annotator"), std::string::npos);
  EXPECT_TRUE(applyHumanPointEdits(s, R"({"invalid": false})").valid);
  EXPECT_EQ(applyHumanPointEdits(s, "{}").indices, s.indices);
  for (const char* bad :
       {"[", "[]", R"({"removed": 3})", R"({"removed": [-1]})", R"({"added": [[1, 2]]})",
        R"({"added": [["a", 2, 3]]})", R"({"invalid": 1})"}) {
    try {
      applyHumanPointEdits(s, bad, "project frame 12");
      ADD_FAILURE() << "no error for " << bad;
    } catch (const FormatError& e) {
      EXPECT_EQ(e.file(), "project frame 12");
    }
  }
}

TEST(HumanPointsScore, MicroAveragedOverFrames) {
  std::vector<HumanPointsFrame> truth(3), found(3);
  for (int i = 0; i < 3; ++i) truth[i].frameId = found[i].frameId = i;
  truth[0].indices = {1, 2, 3, 4};
  found[0].indices = {3, 4, 5};  // tp 2 fp 1 fn 2
  truth[1].indices = {10, 11};
  found[1].indices = {10, 11};  // perfect
  truth[2].indices = {20, 21, 22, 23, 24, 25};
  found[2].indices = {20, 21, 22, 23, 24, 25};
  found[2].valid = false;  // counts as nothing found: fn 6
  const HumanPointsScore s = scoreHumanPoints(found, truth);
  EXPECT_EQ(s.truePositives, 4u);
  EXPECT_EQ(s.falsePositives, 1u);
  EXPECT_EQ(s.falseNegatives, 8u);
  EXPECT_DOUBLE_EQ(s.precision, 4.0 / 5.0);
  EXPECT_DOUBLE_EQ(s.recall, 4.0 / 12.0);
  EXPECT_DOUBLE_EQ(s.perFrame[0].precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.perFrame[0].recall, 0.5);
  const auto worst = worstFrames(s, 2);
  ASSERT_EQ(worst.size(), 2u);
  EXPECT_EQ(worst[0].frameId, 2);
  EXPECT_EQ(worst[1].frameId, 0);
  HumanPointsScoreOptions asIs;
  asIs.invalidFramesAreEmpty = false;
  EXPECT_DOUBLE_EQ(scoreHumanPoints(found, truth, asIs).recall, 10.0 / 12.0);
}

// Measurement on three seeds and longer captures (run by hand: --gtest_also_run_disabled_tests).
TEST(SequenceSegmentationMeasure, DISABLED_ThreeSeeds) {
  test::TempDir tmp("segment3");
  const double seconds =
      std::getenv("S4D_SEGMENT_SECONDS") ? std::atof(std::getenv("S4D_SEGMENT_SECONDS")) : 20.0;
  const bool full = std::getenv("S4D_SEGMENT_FULL") != nullptr;  // 128 x 1024 LiDAR
  const int onlySeed =
      std::getenv("S4D_SEGMENT_SEED") ? std::atoi(std::getenv("S4D_SEGMENT_SEED")) : 0;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    if (onlySeed && seed != std::uint64_t(onlySeed)) continue;
    synth::SynthOptions o = synth::lightSynthOptions(seconds);
    if (full) o.lidarBeams = 128, o.lidarColumns = 1024;
    o.seed = seed;
    o.sequenceName = "seq00" + std::to_string(seed) + "_synth";
    const Capture c = segmentCapture(o, tmp.path() / o.sequenceName);
    print(("seed " + std::to_string(seed)).c_str(), c);
  }
}

}  // namespace
}  // namespace s4d::points
