#pragma once
// One video shared between threads: a VideoReader behind a mutex, a DecodedFrameCache, and a
// prefetch worker (std::thread + condition variable). The GUI asks for the playhead frame
// with request(); the worker decodes it, then the next few frames, and reports each through
// the ready callback. frame() is the blocking, thread-safe path for any caller.

#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "core/video/decoded_frame_cache.h"
#include "core/video/video_reader.h"

namespace s4d {

struct VideoFrameSourceOptions {
  VideoReaderOptions reader;
  std::size_t cacheMegabytes = 512;  // ~80 frames of 1080p RGB
  int prefetchAhead = 8;             // frames decoded after each requested frame
};

struct FrameResult {
  int index = -1;
  int width = 0, height = 0;               // requested output size (0 = native)
  std::shared_ptr<const ImageRgb8> image;  // nullptr when it failed
  std::string error;                       // why it failed (names the file)
  bool prefetched = false;                 // decoded ahead, not asked for
};

class VideoFrameSource {
 public:
  using ReadyCallback = std::function<void(const FrameResult&)>;

  // Opens the video (FormatError as VideoReader) and starts the worker.
  explicit VideoFrameSource(const std::filesystem::path& path,
                            const VideoFrameSourceOptions& options = {});
  ~VideoFrameSource();  // stops the worker (an in-flight frame finishes first)
  VideoFrameSource(const VideoFrameSource&) = delete;
  VideoFrameSource& operator=(const VideoFrameSource&) = delete;

  // Immutable after opening: safe from any thread.
  const VideoInfo& info() const { return info_; }
  const VideoIndex& index() const { return index_; }

  // Blocking and thread-safe: the cached frame or one decoded now. Throws like
  // VideoReader::frame.
  std::shared_ptr<const ImageRgb8> frame(int index, int width = 0, int height = 0);
  // Non-blocking: the cached frame, or nullptr.
  std::shared_ptr<const ImageRgb8> cachedFrame(int index, int width = 0, int height = 0);

  // Non-blocking: decode `index` (then prefetch after it) on the worker. A new request
  // replaces the pending one, and stops prefetching for the old one.
  void request(int index, int width = 0, int height = 0);
  // Runs on the worker thread for every frame it produced (requested or prefetched). Set it
  // before the first request; the callback must not call request() re-entrantly for long work.
  void setReadyCallback(ReadyCallback callback);

  DecodedFrameCache& cache() { return cache_; }
  VideoReader::Stats readerStats();

 private:
  struct Request {
    int index = -1, width = 0, height = 0;
    long generation = 0;
  };
  void workerLoop();
  std::shared_ptr<const ImageRgb8> decodeLocked(const FrameKey& key);
  void deliver(const FrameResult& result);

  VideoFrameSourceOptions options_;
  std::mutex readerMutex_;  // guards reader_
  VideoReader reader_;
  VideoInfo info_;
  VideoIndex index_;
  DecodedFrameCache cache_;

  std::mutex stateMutex_;  // guards the fields below
  std::condition_variable wake_;
  Request pending_;
  long generation_ = 0;
  bool stop_ = false;
  ReadyCallback callback_;
  std::thread worker_;
};

}  // namespace s4d
