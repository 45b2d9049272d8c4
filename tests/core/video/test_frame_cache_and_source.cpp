#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "core/base/error.h"
#include "core/video/decoded_frame_cache.h"
#include "core/video/video_frame_source.h"
#include "core/video/video_writer.h"
#include "test_support.h"
#include "video_test_util.h"

using namespace s4d;

namespace {

std::shared_ptr<const ImageRgb8> imageOfBytes(int w, int h, std::uint8_t fill) {
  auto image = std::make_shared<ImageRgb8>(w, h);
  std::fill(image->pixels.begin(), image->pixels.end(), fill);
  return image;
}

std::filesystem::path patternVideo(const test::TempDir& dir, int frames) {
  VideoWriterOptions o;
  o.width = test::kPatternBits * test::kPatternBand;
  o.height = 64;
  const auto file = dir / "pattern.mp4";
  VideoWriter w(file, o);
  ImageRgb8 image(o.width, o.height);
  for (int i = 0; i < frames; ++i) {
    test::drawPattern(image, i);
    w.write(image);
  }
  w.close();
  return file;
}

// Collects worker results; waits (with a deadline, no polling) for a given frame.
struct Collector {
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<FrameResult> results;
  void operator()(const FrameResult& r) {
    {
      std::lock_guard lock(mutex);
      results.push_back(r);
    }
    cv.notify_all();
  }
  bool waitFor(int index) {
    std::unique_lock lock(mutex);
    return cv.wait_for(lock, std::chrono::seconds(20), [&] {
      for (const auto& r : results)
        if (r.index == index) return true;
      return false;
    });
  }
};

}  // namespace

TEST(DecodedFrameCache, EvictsLeastRecentlyUsedWithinTheByteBudget) {
  // Each 10x10 RGB image is 300 bytes: a 1000-byte budget holds three.
  DecodedFrameCache cache(1000);
  for (int i = 0; i < 3; ++i) cache.put({i, 0, 0}, imageOfBytes(10, 10, i));
  EXPECT_EQ(cache.size(), 3u);
  EXPECT_EQ(cache.bytesUsed(), 900u);
  ASSERT_TRUE(cache.get({0, 0, 0}));  // 0 becomes the most recent: 1 is now the oldest
  cache.put({3, 0, 0}, imageOfBytes(10, 10, 3));
  EXPECT_FALSE(cache.contains({1, 0, 0}));
  EXPECT_TRUE(cache.contains({0, 0, 0}));
  EXPECT_TRUE(cache.contains({2, 0, 0}));
  EXPECT_EQ(cache.get({3, 0, 0})->pixels[0], 3);
  EXPECT_LE(cache.bytesUsed(), cache.budgetBytes());
  // Same index at another size is another entry; replacing keeps the byte count right.
  cache.put({3, 5, 5}, imageOfBytes(5, 5, 9));
  cache.put({3, 5, 5}, imageOfBytes(5, 5, 8));
  EXPECT_EQ(cache.get({3, 5, 5})->pixels[0], 8);
  EXPECT_EQ(cache.bytesUsed(), 3 * 300u + 75u);  // 975 of 1000: nothing evicted
  EXPECT_EQ(cache.size(), 4u);
  // Larger than the whole budget: not stored, nothing else evicted for it.
  const auto before = cache.size();
  cache.put({9, 0, 0}, imageOfBytes(20, 20, 1));
  EXPECT_FALSE(cache.contains({9, 0, 0}));
  EXPECT_EQ(cache.size(), before);
  cache.setBudget(300);
  EXPECT_LE(cache.bytesUsed(), 300u);
  cache.clear();
  EXPECT_EQ(cache.size(), 0u);
  EXPECT_EQ(cache.bytesUsed(), 0u);
}

TEST(DecodedFrameCache, ConcurrentUseKeepsTheBudget) {
  DecodedFrameCache cache(30 * 300);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&cache, t] {
      std::mt19937 rng(t);
      for (int i = 0; i < 5000; ++i) {
        const int k = static_cast<int>(rng() % 100);
        if (auto hit = cache.get({k, 0, 0})) {
          ASSERT_EQ(hit->pixels[0], k);
        } else {
          cache.put({k, 0, 0}, imageOfBytes(10, 10, static_cast<std::uint8_t>(k)));
        }
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_LE(cache.bytesUsed(), cache.budgetBytes());
  EXPECT_EQ(cache.bytesUsed(), cache.size() * 300);
}

TEST(VideoFrameSource, RequestDecodesOnTheWorkerAndPrefetchesAhead) {
  test::TempDir dir("video");
  VideoFrameSourceOptions o;
  o.prefetchAhead = 5;
  VideoFrameSource source(patternVideo(dir, 90), o);
  Collector collector;
  source.setReadyCallback([&](const FrameResult& r) { collector(r); });
  source.request(40);
  ASSERT_TRUE(collector.waitFor(45));
  std::lock_guard lock(collector.mutex);
  ASSERT_GE(collector.results.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    const auto& r = collector.results[k];
    EXPECT_EQ(r.index, 40 + k);
    EXPECT_EQ(r.prefetched, k > 0);
    ASSERT_TRUE(r.image) << r.error;
    EXPECT_EQ(test::readPattern(*r.image), 40 + k);
    EXPECT_TRUE(source.cachedFrame(40 + k));
  }
  // Prefetching stepped forward: one seek for the whole run.
  EXPECT_EQ(source.readerStats().seeks, 1);
}

TEST(VideoFrameSource, ErrorsComeBackThroughTheCallback) {
  test::TempDir dir("video");
  VideoFrameSource source(patternVideo(dir, 30));
  Collector collector;
  source.setReadyCallback([&](const FrameResult& r) { collector(r); });
  source.request(500);
  ASSERT_TRUE(collector.waitFor(500));
  std::lock_guard lock(collector.mutex);
  EXPECT_FALSE(collector.results.back().image);
  EXPECT_NE(collector.results.back().error.find("out of range"), std::string::npos);
  EXPECT_THROW(source.frame(-1), InvalidArgument);
}

TEST(VideoFrameSource, ManyThreadsGetExactFrames) {
  test::TempDir dir("video");
  VideoFrameSourceOptions o;
  o.cacheMegabytes = 1;  // small: most calls decode
  VideoFrameSource source(patternVideo(dir, 120), o);
  std::atomic<int> wrong{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      std::mt19937 rng(100 + t);
      for (int i = 0; i < 25; ++i) {
        const int k = static_cast<int>(rng() % 120);
        if (test::readPattern(*source.frame(k)) != k) ++wrong;
        if (i % 5 == 0) source.request(k);  // the worker competes for the reader too
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_LE(source.cache().bytesUsed(), DecodedFrameCache::megabytes(1));
}

TEST(VideoFrameSource, DestroyedWhileBusyDoesNotHang) {
  test::TempDir dir("video");
  const auto file = patternVideo(dir, 120);
  for (int i = 0; i < 5; ++i) {
    VideoFrameSourceOptions o;
    o.prefetchAhead = 100;
    auto source = std::make_unique<VideoFrameSource>(file, o);
    source->request(i * 7);
    const auto start = std::chrono::steady_clock::now();
    source.reset();  // joins the worker: it must stop after the frame in flight
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
  }
}
