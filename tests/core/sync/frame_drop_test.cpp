// A video that lost frames between two jumps: the generated capture's tracks with a span of
// frames removed (every later frame comes earlier by that many periods, as in a recorder
// that skipped them) gives a piecewise clock; the untouched capture gives one segment.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/base/job.h"
#include "core/formats/coco_json.h"
#include "core/formats/mot_text.h"
#include "core/sync/sequence_sync.h"
#include "core/synth/generator.h"
#include "cached_capture.h"
#include "test_support.h"

namespace s4d::sync {
namespace {
namespace fs = std::filesystem;

class FrameDrop : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("syncdrop");
    synth::SynthOptions o = synth::lightSynthOptions(20);
    o.seed = 1;  // its video shows all four jumps
    o.lidarBeams = 128;
    o.videoOffset = 0.18;
    o.imuOffset = -1.2;
    test::generateCaptureCached(o, dir_->path());
    std::ifstream f(dir_->path() / "ground_truth" / "sync.json");
    truth_ = new nlohmann::json(nlohmann::json::parse(f));
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete truth_;
  }
  static fs::path fileEnding(const std::string& suffix) {
    for (const auto& e : fs::directory_iterator(dir_->path()))
      if (e.path().filename().string().ends_with(suffix)) return e.path();
    return {};
  }
  static fs::path motFile() { return fileEnding("_tracks_mot.txt"); }
  static test::TempDir* dir_;
  static nlohmann::json* truth_;
};
test::TempDir* FrameDrop::dir_ = nullptr;
nlohmann::json* FrameDrop::truth_ = nullptr;

TEST_F(FrameDrop, NoDropGivesOneSegment) {
  const SequenceSync s = synchronizeSequence(dir_->path());
  ASSERT_TRUE(s.video.fit) << s.video.message;
  EXPECT_FALSE(s.video.fit->frameDrop());
  EXPECT_EQ(s.video.fit->clock.segments.size(), 1u);
  EXPECT_GE(s.video.match.pairs.size(), 3u);
  ASSERT_TRUE(s.imu.fit) << s.imu.message;
  EXPECT_FALSE(s.imu.fit->frameDrop());
}

TEST_F(FrameDrop, DroppedVideoFramesGiveAPiecewiseModel) {
  const std::vector<double> apex = (*truth_)["jump_apex"]["video"];
  ASSERT_GE(apex.size(), 4u);
  const double fps = 30.0;
  const int lost = 9;  // 0.3 s
  // Between the second and the third jump: two jumps on either side of the drop.
  const int first = static_cast<int>(std::lround(0.5 * (apex[1] + apex[2]) * fps));
  const fs::path mot = motFile();
  ASSERT_FALSE(mot.empty());
  const fs::path original = mot.string() + ".orig";
  fs::copy_file(mot, original, fs::copy_options::overwrite_existing);
  std::vector<MotRecord> kept;
  for (MotRecord r : readMotRecords(original)) {
    if (r.detection.frame >= first && r.detection.frame < first + lost) continue;
    if (r.detection.frame >= first + lost) r.detection.frame -= lost;
    kept.push_back(r);
  }
  writeMotRecords(mot, kept);
  // The detector's keypoints (COCO results, image id = frame) lose the same frames.
  const fs::path coco = fileEnding("_detections_coco.json");
  ASSERT_FALSE(coco.empty());
  const fs::path cocoOriginal = coco.string() + ".orig";
  fs::copy_file(coco, cocoOriginal, fs::copy_options::overwrite_existing);
  std::vector<CocoResult> keptCoco;
  for (CocoResult r : readCocoResults(cocoOriginal)) {
    if (r.imageId >= first && r.imageId < first + lost) continue;
    if (r.imageId >= first + lost) r.imageId -= lost;
    keptCoco.push_back(r);
  }
  writeCocoResults(coco, keptCoco);
  const SequenceSync s = synchronizeSequence(dir_->path());
  fs::rename(original, mot);
  fs::rename(cocoOriginal, coco);

  ASSERT_TRUE(s.video.fit) << s.video.message;
  const ClockFit& fit = *s.video.fit;
  std::string pairs;
  for (const PeakPair& p : s.video.match.pairs)
    pairs += " (" + std::to_string(p.stream) + ", " + std::to_string(p.master) + ")";
  ASSERT_TRUE(fit.frameDrop()) << s.video.match.message << ";" << pairs;
  ASSERT_EQ(fit.clock.segments.size(), 2u);
  // The second segment starts between the jumps around the drop (stream clock) and maps
  // later frames `lost` periods later.
  const double start = fit.clock.segments[1].streamStart;
  EXPECT_GT(start, apex[1]);
  EXPECT_LT(start, apex[2] - lost / fps);
  // Each segment's offset comes from two video peaks timed to 10-20 ms each.
  EXPECT_NEAR(fit.clock.segments[1].model.offset - fit.clock.segments[0].model.offset, lost / fps,
              0.05);
  const double offset = (*truth_)["video"]["offset"];
  EXPECT_NEAR(fit.clock.segments[0].model.offset, offset, 0.03);
  // The IMU is untouched.
  ASSERT_TRUE(s.imu.fit);
  EXPECT_FALSE(s.imu.fit->frameDrop());
}

}  // namespace
}  // namespace s4d::sync
