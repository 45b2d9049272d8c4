#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "core/base/error.h"
#include "core/video/video_reader.h"
#include "test_support.h"
#include "video_test_util.h"

using namespace s4d;

namespace {

std::filesystem::path video(const std::string& name) {
  return test::sharedTestData() / "video" / name;
}

const char* kCleanVideos[] = {"mmhuman3d_single_person_demo.mp4", "mmhuman3d_multi_person_demo.mp4",
                              "mmpose_demo.mp4"};

}  // namespace

TEST(VideoReader, IndexMatchesFfprobeFramesOnRealBFrameVideos) {
  for (const char* name : kCleanVideos) {
    SCOPED_TRACE(name);
    VideoReader reader(video(name));
    const auto frames = test::probeFrames(video(name));
    ASSERT_FALSE(frames.empty());
    ASSERT_EQ(reader.frameCount(), static_cast<int>(frames.size()));
    EXPECT_EQ(reader.info().indexSource, VideoIndexSource::SampleTable);
    for (int i = 0; i < reader.frameCount(); ++i) {
      EXPECT_EQ(reader.index().frames[i].pts, frames[i].pts) << "frame " << i;
      EXPECT_EQ(reader.index().frames[i].isKey, frames[i].key) << "frame " << i;
    }
    EXPECT_EQ(reader.info().codec, "h264");
  }
}

TEST(VideoReader, JitteryVlcFileIndexMatchesFfprobePackets) {
  // opencv_doc_box.mp4 has B-frames but no composition offsets (pts == dts for every
  // packet) and an edit list that discards its last packet: ffprobe shows 455 frames.
  const auto file = video("opencv_doc_box.mp4");
  VideoReader reader(file);
  const auto frames = test::probeFrames(file);
  const auto packets = test::probePackets(file);
  std::vector<std::int64_t> shown;
  for (const auto& p : packets)
    if (!p.discard) shown.push_back(p.pts);
  std::sort(shown.begin(), shown.end());
  ASSERT_EQ(frames.size(), 455u);
  ASSERT_EQ(reader.frameCount(), static_cast<int>(frames.size()));
  ASSERT_EQ(shown.size(), frames.size());
  for (int i = 0; i < reader.frameCount(); ++i)
    ASSERT_EQ(reader.index().frames[i].pts, shown[i]) << "frame " << i;
  EXPECT_TRUE(reader.info().hasAudio);
  EXPECT_EQ(reader.info().width, 640);
  EXPECT_EQ(reader.info().height, 480);
  EXPECT_NEAR(reader.info().fps, 454.0 / 15.151, 1e-3);
}

TEST(VideoReader, RandomSeeksEqualSequentialDecodeOnRealVideos) {
  for (const char* name :
       {"mmhuman3d_single_person_demo.mp4", "mmpose_demo.mp4", "opencv_doc_box.mp4"}) {
    SCOPED_TRACE(name);
    std::vector<std::uint64_t> sequential;
    {
      VideoReader reader(video(name));
      for (int i = 0; i < reader.frameCount(); ++i)
        sequential.push_back(test::pixelHash(reader.nextFrame()));
      EXPECT_EQ(reader.stats().seeks, 1);  // the first frame only
    }
    VideoReader reader(video(name));
    std::vector<int> order(sequential.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::mt19937 rng(7);
    std::shuffle(order.begin(), order.end(), rng);
    order.resize(std::min<std::size_t>(order.size(), 12));
    for (int i : order) ASSERT_EQ(test::pixelHash(reader.frame(i)), sequential[i]) << "frame " << i;
  }
}
