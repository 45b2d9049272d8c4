#pragma once
// Exact, frame-accurate access to one video stream of a file (MP4/MOV/MKV, any codec FFmpeg
// decodes). frame(i) returns exactly the i-th frame in presentation order, also with
// B-frames and variable frame rate; stepping forward never re-seeks. Not thread-safe: use
// one reader per thread, or VideoFrameSource (video_frame_source.h) to share one.

#include <filesystem>
#include <memory>
#include <string>

#include "core/base/job.h"
#include "core/model/image.h"
#include "core/video/video_index.h"

namespace s4d {

struct VideoReaderOptions {
  // Index cache file; empty = no cache. Rebuilt when the video's size or mtime changed.
  std::filesystem::path indexCache;
  // Decoder threads (0 = one per core). Frame threading decodes several frames at once: on
  // 1080p GOP-30 H.264 it cut the median random seek from 55 to 37 ms, and single steps
  // went from 4.4 to 5.7 ms (bench_video). It is off by default: with frame threads the
  // decoder reports a corrupt packet late, after frames decoded from it were handed out, and
  // a damaged file could then show a neighbour's picture under a frame's index (seen once in
  // VideoBadInput.OverwrittenBytesInTheMiddleNeverReturnAWrongFrame). Slice threads only.
  int decoderThreads = 2;
  bool frameThreading = false;
  // Frames the decoder flags as damaged (corrupt data concealed, references missing) raise a
  // FormatError by default; true returns them anyway, with a logged warning.
  bool acceptDamagedFrames = false;
  // Progress and cancellation of a slow index build (packet or decode scan of a file without
  // a usable sample table); nullptr = none. Must outlive the constructor call only.
  JobContext* job = nullptr;
};

struct VideoInfo {
  int width = 0, height = 0;  // coded picture size (before rotation)
  int frameCount = 0;
  double fps = 0;              // average: (frames - 1) / (last - first timestamp)
  double durationSeconds = 0;  // first frame to the end of the last frame
  std::string codec;           // FFmpeg codec name: "h264", "hevc", ...
  double rotationDegrees = 0;  // clockwise rotation to apply for display (0, 90, 180, 270)
  int streamIndex = -1;
  bool hasAudio = false;
  VideoIndexSource indexSource = VideoIndexSource::SampleTable;
  bool indexFromCache = false;
};

class VideoReader {
 public:
  // Opens the best video stream. Throws FormatError(path, problem) for a missing file, a file
  // without a decodable video stream, or a corrupt container.
  explicit VideoReader(const std::filesystem::path& path, const VideoReaderOptions& options = {});
  ~VideoReader();
  VideoReader(VideoReader&&) noexcept;
  VideoReader& operator=(VideoReader&&) noexcept;

  const std::filesystem::path& path() const;
  const VideoInfo& info() const;
  const VideoIndex& index() const;
  int frameCount() const { return info().frameCount; }
  // Seconds from the first frame to frame `index`.
  double frameTime(int index) const;
  // Nearest frame to `seconds` (clamped to the first/last frame).
  int frameIndexAt(double seconds) const;

  // Exactly frame `index` (presentation order) as RGB. outWidth/outHeight > 0 scale the
  // result (thumbnails); 0 keeps the coded size. Throws InvalidArgument for an index out of
  // range, FormatError when that frame cannot be decoded (corrupt or truncated data).
  ImageRgb8 frame(int index, int outWidth = 0, int outHeight = 0);
  // The frame after the last one returned (frame 0 at first): sequential decoding.
  ImageRgb8 nextFrame(int outWidth = 0, int outHeight = 0);
  // Display index of the last frame returned, -1 before the first.
  int position() const;

  // Diagnostics: how many seeks and decoded frames were needed so far.
  struct Stats {
    long seeks = 0;
    long decodedFrames = 0;
    long decodeErrors = 0;
  };
  Stats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace s4d
