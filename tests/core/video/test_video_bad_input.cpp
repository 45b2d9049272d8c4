// Broken inputs must give a FormatError/InvalidArgument naming the file, never a crash or a
// wrong frame returned silently.
#include <gtest/gtest.h>

#include <fstream>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/video/video_reader.h"
#include "core/video/video_writer.h"
#include "test_support.h"
#include "video_test_util.h"

using namespace s4d;

namespace {

std::filesystem::path realVideo() {
  return test::sharedTestData() / "video" / "mmhuman3d_single_person_demo.mp4";
}

void copyPrefix(const std::filesystem::path& from, const std::filesystem::path& to,
                double fraction) {
  const auto bytes = readFileBytes(from);
  const auto n = static_cast<std::size_t>(bytes.size() * fraction);
  writeFileAtomic(to, std::string_view(reinterpret_cast<const char*>(bytes.data()), n));
}

void expectFormatErrorNaming(const std::filesystem::path& file) {
  try {
    VideoReader reader(file);
    FAIL() << "expected FormatError for " << file;
  } catch (const FormatError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_FALSE(e.problem().empty());
  }
}

std::filesystem::path patternVideo(const test::TempDir& dir, bool faststart) {
  VideoWriterOptions o;
  o.width = test::kPatternBits * test::kPatternBand;
  o.height = 64;
  o.faststart = faststart;
  const auto file = dir / (faststart ? "front.mp4" : "back.mp4");
  VideoWriter w(file, o);
  ImageRgb8 image(o.width, o.height);
  for (int i = 0; i < 120; ++i) {
    test::drawPattern(image, i);
    w.write(image);
  }
  w.close();
  return file;
}

}  // namespace

TEST(VideoBadInput, MissingFileFolderAndNonVideo) {
  test::TempDir dir("video");
  expectFormatErrorNaming(dir / "nope.mp4");
  expectFormatErrorNaming(dir.path());
  writeFileAtomic(dir / "notes.mp4", "this is a text file, not a video\n");
  expectFormatErrorNaming(dir / "notes.mp4");
  writeFileAtomic(dir / "empty.mp4", "");
  expectFormatErrorNaming(dir / "empty.mp4");
  // A real file of another kind: a PCD point cloud.
  expectFormatErrorNaming(test::sharedTestData() / "lidar/pcl_testdata/bun0.pcd");
}

TEST(VideoBadInput, RealFileCutInHalfIsRefused) {
  // This file keeps its moov box at the end: half of it has no sample table at all.
  test::TempDir dir("video");
  copyPrefix(realVideo(), dir / "half.mp4", 0.5);
  expectFormatErrorNaming(dir / "half.mp4");
}

TEST(VideoBadInput, TruncatedFaststartFileServesWhatIsThereAndNamesTheRest) {
  test::TempDir dir("video");
  const auto full = patternVideo(dir, true);
  copyPrefix(full, dir / "cut.mp4", 0.5);
  VideoReader reader(dir / "cut.mp4");
  // Samples whose data is gone are left out of the index; the rest reads back exactly.
  ASSERT_GT(reader.frameCount(), 10);
  ASSERT_LT(reader.frameCount(), 120);
  int good = 0;
  for (int i = 0; i < reader.frameCount(); ++i) {
    try {
      const int got = test::readPattern(reader.frame(i));
      ASSERT_EQ(got, i);  // never a wrong frame
      ++good;
    } catch (const FormatError& e) {
      EXPECT_EQ(e.file(), (dir / "cut.mp4").string());  // a frame that needs missing data
    }
  }
  EXPECT_GT(good, 10);
  EXPECT_THROW(reader.frame(reader.frameCount()), InvalidArgument);
}

TEST(VideoBadInput, OverwrittenBytesInTheMiddleNeverReturnAWrongFrame) {
  test::TempDir dir("video");
  const auto full = patternVideo(dir, false);
  auto bytes = readFileBytes(full);
  // Garbage over part of the media data (the moov at the end is intact).
  for (std::size_t i = bytes.size() / 5; i < bytes.size() * 3 / 10; ++i)
    bytes[i] = (i * 131) & 0xFF;
  const auto bad = dir / "garbled.mp4";
  writeFileAtomic(bad, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  VideoReader reader(bad);
  ASSERT_EQ(reader.frameCount(), 120);
  int exact = 0;
  for (int i = 0; i < 120; ++i) {
    try {
      const auto image = reader.frame(i);
      const int got = test::readPattern(image);
      // Damaged pictures may be unreadable (-1) but must not be another frame's picture.
      if (got >= 0 && got == i) ++exact;
      EXPECT_TRUE(got == -1 || got == i) << "frame " << i << " read as " << got;
    } catch (const FormatError& e) {
      EXPECT_EQ(e.file(), bad.string());
    }
  }
  EXPECT_GT(exact, 60);
}

TEST(VideoBadInput, OutOfRangeRequestsAreInvalidArguments) {
  VideoReader reader(realVideo());
  EXPECT_THROW(reader.frame(-1), InvalidArgument);
  EXPECT_THROW(reader.frame(reader.frameCount()), InvalidArgument);
  EXPECT_THROW(reader.frameTime(reader.frameCount()), InvalidArgument);
  EXPECT_THROW(reader.frame(0, -4, 10), InvalidArgument);
  try {
    reader.frame(100000);
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(realVideo().string()), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("100000"), std::string::npos);
  }
  // Still usable after bad requests.
  EXPECT_EQ(reader.frame(3).width, 1080);
  for (int i = 0; i < 3; ++i) reader.nextFrame();
  EXPECT_EQ(reader.position(), 6);
}

TEST(VideoIndexCache, ReopenUsesCacheAndRebuildsWhenTheVideoChanges) {
  test::TempDir dir("video");
  const auto video = dir / "v.mp4";
  std::filesystem::copy_file(realVideo(), video);
  const auto cache = dir / "cache/v.s4dvidx";
  VideoReaderOptions o;
  o.indexCache = cache;
  std::vector<VideoFrameEntry> first;
  {
    VideoReader reader(video, o);
    EXPECT_FALSE(reader.info().indexFromCache);
    first = reader.index().frames;
  }
  ASSERT_TRUE(std::filesystem::exists(cache));
  {
    VideoReader reader(video, o);
    EXPECT_TRUE(reader.info().indexFromCache);
    ASSERT_EQ(reader.index().frames.size(), first.size());
    for (std::size_t i = 0; i < first.size(); ++i) {
      EXPECT_EQ(reader.index().frames[i].pts, first[i].pts);
      EXPECT_EQ(reader.index().frames[i].seekTs, first[i].seekTs);
      EXPECT_EQ(reader.index().frames[i].keyFrame, first[i].keyFrame);
    }
    EXPECT_EQ(test::pixelHash(reader.frame(30)), test::pixelHash(VideoReader(video).frame(30)));
  }
  // A different video under the same name: the stale cache is not used.
  std::filesystem::remove(video);
  std::filesystem::copy_file(test::sharedTestData() / "video/mmpose_demo.mp4", video);
  {
    VideoReader reader(video, o);
    EXPECT_FALSE(reader.info().indexFromCache);
    EXPECT_EQ(reader.info().width, 960);
  }
  // A corrupt cache is ignored and replaced.
  writeFileAtomic(cache, "S4DVIDX1 garbage");
  {
    VideoReader reader(video, o);
    EXPECT_FALSE(reader.info().indexFromCache);
  }
  EXPECT_TRUE(VideoReader(video, o).info().indexFromCache);
}

TEST(VideoBadInput, GarbledRealFileDecodesOrFailsCleanly) {
  test::TempDir dir("video");
  auto bytes = readFileBytes(realVideo());
  std::vector<std::uint64_t> clean;
  {
    VideoReader reader(realVideo());
    for (int i = 0; i < reader.frameCount(); ++i)
      clean.push_back(test::pixelHash(reader.nextFrame()));
  }
  for (std::size_t i = bytes.size() * 2 / 5; i < bytes.size() * 2 / 5 + 4096; ++i) bytes[i] = 0xFF;
  const auto bad = dir / "garbled.mp4";
  writeFileAtomic(bad, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  VideoReader reader(bad);
  ASSERT_EQ(reader.frameCount(), static_cast<int>(clean.size()));
  int same = 0, failed = 0;
  std::vector<int> order;  // forward, then a few backward seeks
  for (int i = 0; i < reader.frameCount(); ++i) order.push_back(i);
  for (int i : {35, 20, 3, 27}) order.push_back(i);
  for (int i : order) {
    try {
      const auto image = reader.frame(i);
      EXPECT_EQ(image.width, 1080);
      same += test::pixelHash(image) == clean[i];
    } catch (const FormatError& e) {
      EXPECT_EQ(e.file(), bad.string());
      ++failed;
    }
  }
  EXPECT_GT(same, 5);                               // frames decoded before the damage are intact
  EXPECT_LT(same, static_cast<int>(order.size()));  // and the damage is real
}
