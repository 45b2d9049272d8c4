#include "core/video/video_frame_source.h"

#include <algorithm>

#include "core/base/error.h"

namespace s4d {

VideoFrameSource::VideoFrameSource(const std::filesystem::path& path,
                                   const VideoFrameSourceOptions& options)
    : options_(options),
      reader_(path, options.reader),
      info_(reader_.info()),
      index_(reader_.index()),
      cache_(DecodedFrameCache::megabytes(options.cacheMegabytes)) {
  worker_ = std::thread([this] { workerLoop(); });
}

VideoFrameSource::~VideoFrameSource() {
  {
    std::lock_guard lock(stateMutex_);
    stop_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

std::shared_ptr<const ImageRgb8> VideoFrameSource::decodeLocked(const FrameKey& key) {
  auto image = std::make_shared<const ImageRgb8>(reader_.frame(key.index, key.width, key.height));
  cache_.put(key, image);
  return image;
}

std::shared_ptr<const ImageRgb8> VideoFrameSource::frame(int index, int width, int height) {
  const FrameKey key{index, width, height};
  if (auto hit = cache_.get(key)) return hit;
  std::lock_guard lock(readerMutex_);
  if (auto hit = cache_.get(key)) return hit;  // the worker may have just made it
  return decodeLocked(key);
}

std::shared_ptr<const ImageRgb8> VideoFrameSource::cachedFrame(int index, int width, int height) {
  return cache_.get(FrameKey{index, width, height});
}

void VideoFrameSource::request(int index, int width, int height) {
  {
    std::lock_guard lock(stateMutex_);
    pending_ = Request{index, width, height, ++generation_};
  }
  wake_.notify_one();
}

void VideoFrameSource::setReadyCallback(ReadyCallback callback) {
  std::lock_guard lock(stateMutex_);
  callback_ = std::move(callback);
}

VideoReader::Stats VideoFrameSource::readerStats() {
  std::lock_guard lock(readerMutex_);
  return reader_.stats();
}

void VideoFrameSource::deliver(const FrameResult& result) {
  ReadyCallback callback;
  {
    std::lock_guard lock(stateMutex_);
    callback = callback_;
  }
  if (callback) callback(result);
}

void VideoFrameSource::workerLoop() {
  long served = 0;  // generation of the last request taken
  for (;;) {
    Request job;
    {
      std::unique_lock lock(stateMutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != served; });
      if (stop_) return;
      job = pending_;
      served = job.generation;
    }
    // Prefetch stays inside the video; an out-of-range request still gets its error back.
    const int last = std::max(job.index, std::min(job.index + std::max(options_.prefetchAhead, 0),
                                                  index_.frameCount() - 1));
    for (int i = job.index; i <= last; ++i) {
      {
        std::lock_guard lock(stateMutex_);
        if (stop_) return;
        if (generation_ != served) break;  // a newer request: drop the rest of this one
      }
      FrameResult result;
      result.index = i;
      result.width = job.width;
      result.height = job.height;
      result.prefetched = i != job.index;
      const FrameKey key{i, job.width, job.height};
      try {
        result.image = cache_.get(key);
        if (!result.image) {
          std::lock_guard lock(readerMutex_);
          result.image = decodeLocked(key);
        }
      } catch (const Error& e) {
        result.error = e.what();
      }
      deliver(result);
      if (!result.image && !result.prefetched) break;  // the asked-for frame failed
    }
  }
}

}  // namespace s4d
