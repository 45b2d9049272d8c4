// The HOG detector and the video runner on real pedestrian clips (no true boxes there:
// counts and plausibility) and on a generated sequence whose true boxes are known.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>

#include "core/base/error.h"
#include "core/detect/detection_scoring.h"
#include "core/detect/hog_person_detector.h"
#include "core/detect/video_detection.h"
#include "core/npz/npz.h"
#include "core/synth/generator.h"
#include "core/video/video_reader.h"
#include "cached_capture.h"
#include "test_support.h"

namespace s4d::detect {
namespace {

namespace fs = std::filesystem;

fs::path clip(const std::string& name) {
  return test::sharedTestData() / "video" / name;
}

// Boxes every frame of a clip; checks each one lies in the picture and is upright.
// Frames 0..lastFrame (-1: all).
VideoDetectionResult runOnClip(const std::string& name, int stride, const HogDetectorOptions& o,
                               int lastFrame = -1) {
  VideoReader video(clip(name));
  HogPersonDetector hog(o);
  VideoDetectionOptions options;
  options.stride = stride;
  options.lastFrame = lastFrame;
  VideoDetectionResult r = detectPeopleInVideo(video, hog, options);
  for (const Detection& d : r.detections) {
    EXPECT_GE(d.box.x1, 0);
    EXPECT_GE(d.box.y1, 0);
    EXPECT_LE(d.box.x2, video.info().width);
    EXPECT_LE(d.box.y2, video.info().height);
    EXPECT_GT(d.box.height(), 1.3 * d.box.width()) << "frame " << d.frame;
    EXPECT_GE(d.frame, 0);
    EXPECT_LT(d.frame, video.frameCount());
  }
  return r;
}

std::map<int, int> countPerFrame(const std::vector<Detection>& dets) {
  std::map<int, int> n;
  for (const auto& d : dets) ++n[d.frame];
  return n;
}

TEST(HogRealVideo, FindsTheSinglePersonOnMostFrames) {
  HogDetectorOptions o;
  o.imageScale = 0.3;  // 1080 x 1920 portrait: the person is several hundred pixels tall
  const VideoDetectionResult r = runOnClip("mmhuman3d_single_person_demo.mp4", 1, o, 19);
  const auto n = countPerFrame(r.detections);
  EXPECT_EQ(r.keyframes.size(), 20u);
  // A box on most of the 20 frames, at most one false one beside the person.
  EXPECT_GE(n.size(), 15u);
  for (const auto& [f, c] : n) EXPECT_LE(c, 2) << "frame " << f;
  std::cout << "[ measured ] single person: " << r.detections.size() << " boxes on " << n.size()
            << "/20 frames, " << r.keyframesPerSecond() << " frames/s at 324x576\n";
}

TEST(HogRealVideo, SeesTwoPeopleInTheMultiPersonClip) {
  HogDetectorOptions o;
  o.imageScale = 0.3;
  const VideoDetectionResult r = runOnClip("mmhuman3d_multi_person_demo.mp4", 1, o, 19);
  const auto n = countPerFrame(r.detections);
  const int twoOrMore =
      int(std::count_if(n.begin(), n.end(), [](auto& p) { return p.second >= 2; }));
  std::cout << "[ measured ] multi person: " << r.detections.size() << " boxes on " << n.size()
            << "/20 frames, " << twoOrMore << " frames with 2+\n";
  EXPECT_GE(twoOrMore, 5);  // measured 7 at this scale (32 of 40 frames at scale 0.5)
}

TEST(HogRealVideo, FindsPedestriansInTheStreetClip) {
  const VideoDetectionResult r = runOnClip("mmpose_demo.mp4", 1, HogDetectorOptions{});
  const auto n = countPerFrame(r.detections);
  std::cout << "[ measured ] street: " << r.detections.size() << " boxes on " << n.size()
            << "/5 frames\n";
  EXPECT_GE(n.size(), 3u);
}

TEST(HogRealVideo, StrideInterpolatesTheFramesInBetween) {
  HogDetectorOptions o;
  o.imageScale = 0.3;
  const VideoDetectionResult every = runOnClip("mmhuman3d_single_person_demo.mp4", 1, o, 19);
  const VideoDetectionResult strided = runOnClip("mmhuman3d_single_person_demo.mp4", 4, o, 19);
  EXPECT_EQ(strided.keyframes, (std::vector<int>{0, 4, 8, 12, 16, 19}));
  // Keyframe boxes are the same as with stride 1; frames between have interpolated boxes
  // close to what the detector finds there (the person moves slowly).
  std::vector<std::vector<Box2d>> truthLike(20);
  for (const auto& d : every.detections) truthLike[d.frame].push_back(d.box);
  const DetectionScore s = scoreDetections(strided.detections, truthLike);
  std::cout << "[ measured ] stride 4 vs stride 1: recall " << s.recall() << " precision "
            << s.precision() << "\n";
  // Interpolated boxes exist and agree with what the detector finds on those frames.
  const int keyframeBoxes =
      int(std::count_if(strided.detections.begin(), strided.detections.end(),
                        [](const Detection& d) { return d.frame % 4 == 0 || d.frame == 19; }));
  EXPECT_GT(int(strided.detections.size()), keyframeBoxes);
  EXPECT_GT(s.precision(), 0.8);
  EXPECT_GT(s.recall(), 0.4);
}

TEST(HogVideoBadInput, GarbageAndTruncatedFilesAreFormatErrors) {
  test::TempDir dir("detect_bad");
  { std::ofstream(dir / "garbage.mp4") << "this is not a video at all"; }
  try {
    VideoReader video(dir / "garbage.mp4");
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("garbage.mp4"), std::string::npos);
  }
  // The first 40% of a real clip: the index ends early or frames fail to decode.
  {
    std::ifstream in(clip("mmpose_demo.mp4"), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(dir / "cut.mp4", std::ios::binary) << bytes.substr(0, bytes.size() * 2 / 5);
  }
  EXPECT_THROW(
      {
        VideoReader video(dir / "cut.mp4");
        HogPersonDetector hog;
        detectPeopleInVideo(video, hog);
      },
      FormatError);
}

TEST(HogVideoOptions, BadOptionsAreRejected) {
  HogDetectorOptions o;
  o.imageScale = 0;
  EXPECT_THROW(HogPersonDetector{o}, InvalidArgument);
  o = {};
  o.scaleStep = 1.0;
  EXPECT_THROW(HogPersonDetector{o}, InvalidArgument);
  VideoReader video(clip("mmpose_demo.mp4"));
  HogPersonDetector hog;
  VideoDetectionOptions v;
  v.stride = 0;
  EXPECT_THROW(detectPeopleInVideo(video, hog, v), InvalidArgument);
  v = {};
  v.lastFrame = 99;
  EXPECT_THROW(detectPeopleInVideo(video, hog, v), InvalidArgument);
}

TEST(HogVideoJob, CancelStopsTheRun) {
  VideoReader video(clip("mmpose_demo.mp4"));
  HogPersonDetector hog;
  CancellableJobContext job;
  job.cancel();
  EXPECT_THROW(detectPeopleInVideo(video, hog, {}, &job), Cancelled);
}

// A generated sequence with a larger video than the light settings (at 320 x 180 the
// performer is smaller than the 128-pixel HOG window).
class HogSynthetic : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("detect_synth");
    synth::SynthOptions o = synth::lightSynthOptions(6);
    o.videoWidth = 960;
    o.videoHeight = 540;
    test::generateCaptureCached(o, dir_->path());
    seq_ = dir_->path();
  }
  static void TearDownTestSuite() { delete dir_; }
  static test::TempDir* dir_;
  static fs::path seq_;
};
test::TempDir* HogSynthetic::dir_ = nullptr;
fs::path HogSynthetic::seq_;

TEST_F(HogSynthetic, FindsThePerformerAgainstTheTrueBoxes) {
  const NpyArray boxes = NpzReader(seq_ / "ground_truth" / "video_truth.npz").read("boxes");
  const std::vector<double> b = boxes.toDoubles();
  std::vector<std::vector<Box2d>> truth(boxes.dim(0));
  double minH = 1e9, maxH = 0;
  for (std::size_t f = 0; f < truth.size(); ++f) {
    if (std::isnan(b[4 * f])) continue;
    truth[f].push_back({b[4 * f], b[4 * f + 1], b[4 * f + 2], b[4 * f + 3]});
    minH = std::min(minH, truth[f].back().height());
    maxH = std::max(maxH, truth[f].back().height());
  }
  fs::path video;
  for (const auto& e : fs::directory_iterator(seq_ / "rgb_data"))
    if (e.path().extension() == ".MP4" || e.path().extension() == ".mp4") video = e.path();
  VideoReader reader(video);
  HogPersonDetector hog;
  VideoDetectionOptions v;
  v.stride = 3;
  const VideoDetectionResult r = detectPeopleInVideo(reader, hog, v);
  const DetectionScore s = scoreDetections(r.detections, truth);
  std::cout << "[ measured ] synthetic 960x540, performer " << minH << ".." << maxH
            << " px tall: recall " << s.recall() << " precision " << s.precision() << " (TP "
            << s.truePositives << " FP " << s.falsePositives << " FN " << s.falseNegatives << "), "
            << r.framesPerSecond() << " frames/s at stride 3\n";
  // Measured: recall 1.0, precision 0.98 (4 false boxes on 170 frames).
  EXPECT_GT(s.recall(), 0.9);
  EXPECT_GT(s.precision(), 0.85);
}

// The light test settings (320 x 180): the performer is 40..60 px tall, below the HOG
// window; upscaling the frames makes it detectable.
TEST(HogLightSynthetic, ThePerformerNeedsUpscalingAtTheLightResolution) {
  test::TempDir dir("detect_light");
  test::generateCaptureCached(synth::lightSynthOptions(6), dir.path());
  const NpyArray boxes = NpzReader(dir / "ground_truth/video_truth.npz").read("boxes");
  const std::vector<double> b = boxes.toDoubles();
  std::vector<std::vector<Box2d>> truth(boxes.dim(0));
  for (std::size_t f = 0; f < truth.size(); ++f)
    if (!std::isnan(b[4 * f]))
      truth[f].push_back({b[4 * f], b[4 * f + 1], b[4 * f + 2], b[4 * f + 3]});
  fs::path video;
  for (const auto& e : fs::directory_iterator(dir / "rgb_data"))
    if (e.path().extension() == ".MP4" || e.path().extension() == ".mp4") video = e.path();
  VideoDetectionOptions v;
  v.stride = 3;
  v.lastFrame = 44;
  DetectionScoringOptions scoring;
  for (int f = 0; f <= 44; ++f) scoring.frames.push_back(f);
  double recall[2];
  const double scales[2] = {1.0, 3.0};
  for (int i = 0; i < 2; ++i) {
    VideoReader reader(video);
    HogDetectorOptions o;
    o.imageScale = scales[i];
    HogPersonDetector hog(o);
    const VideoDetectionResult r = detectPeopleInVideo(reader, hog, v);
    const DetectionScore s = scoreDetections(r.detections, truth, scoring);
    recall[i] = s.recall();
    std::cout << "[ measured ] light 320x180, image scale " << scales[i] << ": recall "
              << s.recall() << " precision " << s.precision() << ", " << r.framesPerSecond()
              << " frames/s at stride 3\n";
  }
  EXPECT_LT(recall[0], 0.2);
  EXPECT_GT(recall[1], 0.5);
}

}  // namespace
}  // namespace s4d::detect
