// LiDAR frame folders (names, listing, nearest time, lazy loading) and the frame cache.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <thread>

#include "core/pointcloud/lidar_frame_folder.h"
#include "pointcloud_test_util.h"
#include "test_support.h"

namespace s4d {
namespace {
namespace fs = std::filesystem;

TEST(FrameNames, ParseAndFormat) {
  EXPECT_DOUBLE_EQ(*parseFrameTime("1634710215_123"), 1634710215.123);
  EXPECT_DOUBLE_EQ(*parseFrameTime("1634710215.123"), 1634710215.123);
  EXPECT_DOUBLE_EQ(*parseFrameTime("000042"), 42.0);
  EXPECT_DOUBLE_EQ(*parseFrameTime("1634710215_5"), 1634710215.5);
  // 2021-10-26 16:21:29.468 UTC: 18926 days after 1970-01-01.
  EXPECT_DOUBLE_EQ(*parseFrameTime("2021-10-26-16-21-29-468"),
                   18926.0 * 86400 + 16 * 3600 + 21 * 60 + 29.468);
  EXPECT_DOUBLE_EQ(*parseFrameTime("1970-01-01-00-00-00"), 0.0);
  for (const char* bad : {"", "abc", "12_ab", "1_2_3", "frame_0001", "2021-13-26-16-21-29", "-5"})
    EXPECT_FALSE(parseFrameTime(bad).has_value()) << bad;

  EXPECT_EQ(frameFileName(1634710215.123), "1634710215_123.pcd");
  EXPECT_EQ(frameFileName(1634710215.1234), "1634710215_123.pcd");
  EXPECT_EQ(frameFileName(1634710215.0996), "1634710215_100.pcd");
  EXPECT_EQ(frameFileName(7.0), "7_000.pcd");
}

TEST(LidarFrameFolder, RealHesaiFramesNamedByLocalDateTime) {
  test::TempDir dir("frames");
  const fs::path src = test::lidarData("pjlab_top_center_seq5");
  for (const auto& e : fs::directory_iterator(src))
    if (e.path().extension() == ".pcd")
      fs::create_symlink(e.path(), dir / e.path().filename().string());
  test::writeBytes(dir / "notes.txt", "not a frame");
  test::writeBytes(dir / "thumbnail.pcd", "unnamed");
  LidarFrameFolder folder(dir.path());
  ASSERT_EQ(folder.size(), 5u);
  EXPECT_EQ(folder.skippedNames(), std::vector<std::string>{"thumbnail.pcd"});
  EXPECT_EQ(folder.entry(0).path.filename(), "2021-10-26-16-21-29-468.pcd");
  EXPECT_EQ(folder.entry(4).path.filename(), "2021-10-26-16-21-29-868.pcd");
  for (std::size_t i = 0; i < folder.size(); ++i) {
    // Names are local time (UTC+8); the last point of each sweep is the capture time.
    const auto frame = folder.frame(i);
    const double last = *std::max_element(frame->time.begin(), frame->time.end());
    EXPECT_NEAR(folder.time(i) - 8 * 3600, last, 0.002) << i;
  }
  EXPECT_EQ(folder.nearestIndex(folder.time(2) + 0.04), 2u);
  EXPECT_EQ(folder.nearestIndex(folder.time(2) + 0.06), 3u);
  EXPECT_EQ(folder.nearestIndex(0), 0u);
  EXPECT_EQ(folder.nearestIndex(1e12), 4u);
}

TEST(LidarFrameFolder, WriterNamesFramesAndFolderReadsThemBack) {
  test::TempDir dir("frames");
  const double t0 = 1634710215.0;
  for (int i = 9; i >= 0; --i) {  // written out of order
    PointCloud c;
    c.xyz.assign(static_cast<std::size_t>(100 + i), Eigen::Vector3f(float(i), 0, 0));
    const fs::path p = writeLidarFrame(dir.path(), t0 + 0.05 * i, c);
    EXPECT_EQ(p.filename().string(), frameFileName(t0 + 0.05 * i));
  }
  LidarFrameFolder folder(dir.path(), {.cacheBytes = 3 * 112 * 12});
  ASSERT_EQ(folder.size(), 10u);
  for (std::size_t i = 0; i < folder.size(); ++i) {
    EXPECT_NEAR(folder.time(i), t0 + 0.05 * double(i), 1e-6);
    EXPECT_EQ(folder.frame(i)->size(), 100 + i);
    EXPECT_EQ(folder.frame(i)->xyz[0].x(), float(i));
  }
  EXPECT_EQ(folder.nearestIndex(t0 + 0.123), 2u);
  const auto st = folder.cache().stats();
  EXPECT_EQ(st.misses, 10u);
  EXPECT_EQ(st.hits, 10u);
  EXPECT_LE(st.bytes, folder.cache().budget());
  EXPECT_TRUE(folder.cache().contains(9));
  EXPECT_FALSE(folder.cache().contains(0));
  EXPECT_THROW(folder.frame(10), InvalidArgument);
}

TEST(LidarFrameFolder, TwentyThousandFramesListWithoutOpeningFiles) {
  test::TempDir dir("frames");
  std::vector<double> times;
  std::mt19937 rng(1);
  for (int i = 0; i < 20000; ++i) times.push_back(1634710000.0 + 0.05 * i);
  std::vector<double> shuffled = times;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  for (double t : shuffled) std::ofstream(dir / frameFileName(t));  // empty files: never opened
  LidarFrameFolder folder(dir.path());
  ASSERT_EQ(folder.size(), 20000u);
  for (std::size_t i = 0; i < times.size(); ++i) ASSERT_NEAR(folder.time(i), times[i], 1e-6);
  EXPECT_EQ(folder.nearestIndex(1634710000.0 + 0.05 * 12345 + 0.01), 12345u);
  // An empty file is a bad frame: FormatError naming it.
  test::expectFormatError([&] { folder.frame(7); }, folder.entry(7).path, "empty file");
}

TEST(LidarFrameFolder, MissingFolderAndEmptyFolder) {
  test::TempDir dir("frames");
  EXPECT_THROW(LidarFrameFolder(dir / "nope"), FormatError);
  LidarFrameFolder empty(dir.path());
  EXPECT_TRUE(empty.empty());
  EXPECT_THROW(empty.nearestIndex(1.0), InvalidArgument);
}

FrameCache::Frame makeFrame(std::size_t points) {
  auto c = std::make_shared<PointCloud>();
  c->xyz.resize(points);
  return c;
}

TEST(FrameCache, EvictsLeastRecentlyUsedWithinBudget) {
  std::vector<int> loads(10, 0);
  FrameCache cache(3 * 1200, [&](std::size_t i) {
    ++loads[i];
    return makeFrame(100);  // 1200 bytes
  });
  cache.get(0), cache.get(1), cache.get(2);
  cache.get(0);  // 1 is now the least recently used
  cache.get(3);
  EXPECT_TRUE(cache.contains(0));
  EXPECT_FALSE(cache.contains(1));
  EXPECT_TRUE(cache.contains(2) && cache.contains(3));
  EXPECT_EQ(cache.stats().bytes, 3600u);
  EXPECT_EQ(cache.stats().evictions, 1u);
  cache.get(1);
  EXPECT_EQ(loads[1], 2);
  cache.setBudget(1200);
  EXPECT_EQ(cache.stats().entries, 1u);
  EXPECT_TRUE(cache.contains(1));
  // A frame larger than the whole budget is still kept as the newest.
  FrameCache small(10, [](std::size_t) { return makeFrame(1000); });
  small.get(0);
  EXPECT_TRUE(small.contains(0));
  small.get(1);
  EXPECT_FALSE(small.contains(0));
  cache.clear();
  EXPECT_EQ(cache.stats().bytes, 0u);
}

TEST(FrameCache, LoaderErrorsReachCallerAndAreNotCached) {
  int calls = 0;
  FrameCache cache(1 << 20, [&](std::size_t i) -> FrameCache::Frame {
    if (++calls == 1) throw FormatError("f.pcd", "broken");
    return makeFrame(i);
  });
  EXPECT_THROW(cache.get(5), FormatError);
  EXPECT_FALSE(cache.contains(5));
  EXPECT_EQ(cache.get(5)->size(), 5u);
  EXPECT_EQ(calls, 2);
}

TEST(FrameCache, ConcurrentReadersLoadEachFrameOnceAtATime) {
  std::mutex m;
  std::map<std::size_t, int> inFlight;
  std::atomic<int> overlaps{0}, loads{0};
  FrameCache cache(20 * 12000, [&](std::size_t i) {
    {
      std::lock_guard lock(m);
      if (++inFlight[i] > 1) ++overlaps;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    ++loads;
    {
      std::lock_guard lock(m);
      --inFlight[i];
    }
    return makeFrame(1000 + i);  // ~12 KB each, tagged by size
  });
  std::vector<std::thread> threads;
  std::atomic<int> wrong{0};
  for (int t = 0; t < 8; ++t)
    threads.emplace_back([&, t] {
      std::mt19937 rng(t);
      for (int k = 0; k < 400; ++k) {
        const std::size_t i = rng() % 40;
        if (cache.get(i)->size() != 1000 + i) ++wrong;
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(overlaps.load(), 0);
  EXPECT_EQ(wrong.load(), 0);
  const auto st = cache.stats();
  EXPECT_EQ(st.hits + st.misses, 3200u);
  EXPECT_EQ(st.misses, std::size_t(loads.load()));
  EXPECT_LE(st.bytes, cache.budget());
}

}  // namespace
}  // namespace s4d
