// Generated videos whose frames carry their own index: GOP 30 with B-frames, variable frame
// rate, H.265, Matroska. Every seek must land on exactly the frame asked for.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <unistd.h>

#include "core/base/error.h"
#include "core/video/video_reader.h"
#include "core/video/video_writer.h"
#include "test_support.h"
#include "video_test_util.h"

using namespace s4d;

namespace {

constexpr int kW = test::kPatternBits * test::kPatternBand;  // 480
constexpr int kH = 64;

std::filesystem::path writePatternVideo(const std::filesystem::path& file, int frames,
                                        VideoWriterOptions o = {}) {
  o.width = kW;
  o.height = kH;
  VideoWriter writer(file, o);
  ImageRgb8 image(kW, kH);
  for (int i = 0; i < frames; ++i) {
    test::drawPattern(image, i);
    writer.write(image);
  }
  writer.close();
  return file;
}

// Every frame in a shuffled order, then a forward run: all must read back their own index.
void expectExactRandomAccess(VideoReader& reader, int expectedFrames) {
  ASSERT_EQ(reader.frameCount(), expectedFrames);
  std::vector<int> order(expectedFrames);
  for (int i = 0; i < expectedFrames; ++i) order[i] = i;
  std::mt19937 rng(42);
  std::shuffle(order.begin(), order.end(), rng);
  const auto before = reader.stats();
  for (int i : order) ASSERT_EQ(test::readPattern(reader.frame(i)), i) << "seek to frame " << i;
  // Seeks start at the target's own keyframe (GOP 30: about 15 + reorder delay frames on
  // average), not one GOP earlier (that costs 30 more).
  const auto after = reader.stats();
  const double perRequest = double(after.decodedFrames - before.decodedFrames) / order.size();
  EXPECT_LT(perRequest, 22.0) << "frames decoded per random request";
  reader.frame(10);
  const long seeksBefore = reader.stats().seeks;
  for (int i = 11; i < std::min(expectedFrames, 70); ++i)
    ASSERT_EQ(test::readPattern(reader.nextFrame()), i);
  EXPECT_EQ(reader.stats().seeks, seeksBefore) << "stepping forward must not seek";
}

}  // namespace

TEST(VideoWriter, PatternVideoWithGop30AndBFramesSeeksExactly) {
  test::TempDir dir("video");
  const auto file = writePatternVideo(dir / "pattern.mp4", 150);
  EXPECT_FALSE(std::filesystem::exists(dir / ("pattern.mp4.part-" + std::to_string(::getpid()))));
  VideoReader reader(file);
  EXPECT_EQ(reader.info().codec, "h264");
  EXPECT_EQ(reader.info().width, kW);
  EXPECT_EQ(reader.info().height, kH);
  EXPECT_NEAR(reader.info().fps, 30.0, 1e-9);
  EXPECT_NEAR(reader.info().durationSeconds, 5.0, 1e-9);
  const auto probed = test::probeFrames(file);
  ASSERT_EQ(probed.size(), 150u);
  for (int i = 0; i < 150; ++i) {
    EXPECT_EQ(reader.index().frames[i].pts, probed[i].pts);
    EXPECT_EQ(reader.index().frames[i].isKey, i % 30 == 0) << "frame " << i;
    EXPECT_NEAR(reader.frameTime(i), i / 30.0, 1e-9);
  }
  // B-frames are really there: some packet is decoded before an earlier-shown frame.
  bool reordered = false;
  for (int i = 1; i < 150; ++i)
    reordered |= reader.index().frames[i].decodeOrder < reader.index().frames[i - 1].decodeOrder;
  EXPECT_TRUE(reordered);
  expectExactRandomAccess(reader, 150);
  EXPECT_EQ(reader.frameIndexAt(2.0), 60);
  EXPECT_EQ(reader.frameIndexAt(2.0 + 0.4 / 30), 60);
  EXPECT_EQ(reader.frameIndexAt(2.0 + 0.6 / 30), 61);
  EXPECT_EQ(reader.frameIndexAt(-5), 0);
  EXPECT_EQ(reader.frameIndexAt(1e9), 149);
}

TEST(VideoWriter, RationalFrameRateAndThumbnailSize) {
  test::TempDir dir("video");
  VideoWriterOptions o;
  o.fpsNum = 30000;
  o.fpsDen = 1001;
  const auto file = writePatternVideo(dir / "ntsc.mp4", 40, o);
  VideoReader reader(file);
  EXPECT_NEAR(reader.info().fps, 30000.0 / 1001, 1e-6);
  EXPECT_NEAR(reader.frameTime(39), 39 * 1001 / 30000.0, 1e-6);
  const ImageRgb8 thumb = reader.frame(5, 120, 16);  // 5 = bits 0 and 2 set
  ASSERT_EQ(thumb.width, 120);
  ASSERT_EQ(thumb.height, 16);
  EXPECT_GT(thumb.row(8)[3 * 5], 200);   // bit 0 band (x 0..9)
  EXPECT_LT(thumb.row(8)[3 * 15], 50);   // bit 1 band
  EXPECT_GT(thumb.row(8)[3 * 25], 200);  // bit 2 band
}

TEST(VideoWriter, BadOptionsAndFramesAreRejected) {
  test::TempDir dir("video");
  VideoWriterOptions o;
  o.width = 101;
  o.height = 64;
  EXPECT_THROW(VideoWriter(dir / "odd.mp4", o), InvalidArgument);
  o.width = 0;
  EXPECT_THROW(VideoWriter(dir / "zero.mp4", o), InvalidArgument);
  o.width = 64;
  o.fpsNum = 0;
  EXPECT_THROW(VideoWriter(dir / "fps.mp4", o), InvalidArgument);
  o.fpsNum = 25;
  {
    VideoWriter writer(dir / "abandoned.mp4", o);
    EXPECT_THROW(writer.write(ImageRgb8(32, 64)), InvalidArgument);
    writer.write(ImageRgb8(64, 64));
  }  // destroyed without close(): nothing is left behind
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(VideoWriter, Mpeg4FallbackEncoderRoundTrips) {
  test::TempDir dir("video");
  VideoWriterOptions o;
  o.codec = "mpeg4";
  const auto file = writePatternVideo(dir / "mpeg4.mp4", 60, o);
  VideoReader reader(file);
  EXPECT_EQ(reader.info().codec, "mpeg4");
  expectExactRandomAccess(reader, 60);
}

TEST(VideoReader, FfmpegCliGop30WithBPyramidSeeksExactly) {
  test::TempDir dir("video");
  const auto file = dir / "cli.mp4";
  ASSERT_TRUE(test::runFfmpeg("-f lavfi -i color=black:s=480x64:r=25 -frames:v 200 -vf \"" +
                              test::patternFilter() + "\" -c:v libx264 -g 30 -bf 3 -b_strategy 0 " +
                              "-x264-params b-pyramid=normal:scenecut=0 -pix_fmt yuv420p '" +
                              file.string() + "'"));
  VideoReader reader(file);
  EXPECT_EQ(reader.info().indexSource, VideoIndexSource::SampleTable);
  expectExactRandomAccess(reader, 200);
}

TEST(VideoReader, VariableFrameRateTimestampsAndSeeks) {
  test::TempDir dir("video");
  const auto file = dir / "vfr.mp4";
  // Frame N is shown at (40 N + 7 (N^2 mod 5)) ms: irregular, increasing.
  ASSERT_TRUE(test::runFfmpeg(
      "-f lavfi -i color=black:s=480x64:r=25 -frames:v 120 -vf \"" + test::patternFilter() +
      ",settb=1/1000,setpts='(40*N+7*mod(N*N\\,5))/1000/TB'\" -fps_mode passthrough -enc_time_base "
      "1/1000 "
      "-video_track_timescale 1000 -c:v libx264 -g 30 -bf 2 -pix_fmt yuv420p '" +
      file.string() + "'"));
  VideoReader reader(file);
  ASSERT_EQ(reader.frameCount(), 120);
  const auto timeOf = [](int n) { return (40 * n + 7 * ((n * n) % 5)) / 1000.0; };
  const auto probed = test::probeFrames(file);  // setpts may round a tick down: ffprobe decides
  ASSERT_EQ(probed.size(), 120u);
  for (int n = 0; n < 120; ++n) {
    ASSERT_EQ(reader.index().frames[n].pts, probed[n].pts) << "frame " << n;
    ASSERT_NEAR(reader.frameTime(n), (probed[n].pts - probed[0].pts) / 1000.0, 1e-12);
    ASSERT_NEAR(reader.frameTime(n), timeOf(n) - timeOf(0), 0.0015) << "frame " << n;
    ASSERT_EQ(reader.frameIndexAt(timeOf(n) + 0.004), n);
  }
  expectExactRandomAccess(reader, 120);
}

TEST(VideoReader, H265InMatroskaUsesPacketScanAndSeeksExactly) {
  if (test::runCommand("ffmpeg -hide_banner -encoders | grep -q libx265").exitCode != 0)
    GTEST_SKIP() << "libx265 not available";
  test::TempDir dir("video");
  const auto file = dir / "hevc.mkv";
  ASSERT_TRUE(test::runFfmpeg(
      "-f lavfi -i color=black:s=480x64:r=30 -frames:v 90 -vf \"" + test::patternFilter() +
      "\" -c:v libx265 -x265-params "
      "keyint=30:min-keyint=30:bframes=3:log-level=error -pix_fmt yuv420p '" +
      file.string() + "'"));
  VideoReader reader(file);
  EXPECT_EQ(reader.info().codec, "hevc");
  EXPECT_EQ(reader.info().indexSource, VideoIndexSource::PacketScan);
  expectExactRandomAccess(reader, 90);
}

TEST(VideoReader, H265InMp4SeeksExactly) {
  if (test::runCommand("ffmpeg -hide_banner -encoders | grep -q libx265").exitCode != 0)
    GTEST_SKIP() << "libx265 not available";
  test::TempDir dir("video");
  const auto file = dir / "hevc.mp4";
  ASSERT_TRUE(test::runFfmpeg(
      "-f lavfi -i color=black:s=480x64:r=30 -frames:v 90 -vf \"" + test::patternFilter() +
      "\" -c:v libx265 -x265-params "
      "keyint=30:min-keyint=30:bframes=3:log-level=error -pix_fmt yuv420p '" +
      file.string() + "'"));
  VideoReader reader(file);
  EXPECT_EQ(reader.info().indexSource, VideoIndexSource::SampleTable);
  expectExactRandomAccess(reader, 90);
}

TEST(VideoReader, RotationMetadataIsReported) {
  test::TempDir dir("video");
  const auto plain = writePatternVideo(dir / "plain.mp4", 10);
  const auto rotated = dir / "rotated.mp4";
  ASSERT_TRUE(test::runFfmpeg("-i '" + plain.string() + "' -c copy -metadata:s:v:0 rotate=90 '" +
                              rotated.string() + "'"));
  EXPECT_EQ(VideoReader(plain).info().rotationDegrees, 0.0);
  VideoReader reader(rotated);
  // FFmpeg 5.1 stores this tag as a display matrix that ffprobe shows as rotation=90
  // (counter-clockwise); the ffmpeg CLI's autorotate turns frame 1's left band (bit 0) to
  // the bottom: a 90 degree counter-clockwise turn, i.e. 270 degrees clockwise.
  EXPECT_EQ(reader.info().rotationDegrees, 270.0);
  EXPECT_EQ(reader.info().width, kW);  // pictures stay as coded; the GUI rotates for display
  EXPECT_EQ(test::readPattern(reader.frame(7)), 7);
}

namespace {
struct RecordingJob : JobContext {
  double maxProgress = 0;
  int reports = 0;
  bool cancelAt50 = false;
  bool cancelled = false;
  void reportProgress(double f, std::string_view) override {
    maxProgress = std::max(maxProgress, f);
    ++reports;
    if (cancelAt50 && f >= 0.5) cancelled = true;
  }
  bool isCancelled() const override { return cancelled; }
};
}  // namespace

TEST(VideoReader, PacketScanReportsProgressAndCanBeCancelled) {
  test::TempDir dir("video");
  const auto file = dir / "long.mkv";
  ASSERT_TRUE(
      test::runFfmpeg("-f lavfi -i testsrc=size=64x64:rate=30 -frames:v 2000 -c:v mpeg4 "
                      "-g 30 '" +
                      file.string() + "'"));
  RecordingJob job;
  VideoReaderOptions o;
  o.job = &job;
  VideoReader reader(file, o);
  EXPECT_EQ(reader.frameCount(), 2000);
  EXPECT_EQ(reader.info().indexSource, VideoIndexSource::PacketScan);
  EXPECT_GT(job.reports, 3);
  EXPECT_GT(job.maxProgress, 0.8);
  EXPECT_LE(job.maxProgress, 1.0);
  RecordingJob cancelling;
  cancelling.cancelAt50 = true;
  o.job = &cancelling;
  EXPECT_THROW(VideoReader(file, o), Cancelled);
}
