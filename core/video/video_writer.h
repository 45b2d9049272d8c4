#pragma once
// Encodes RGB frames to an MP4 file: H.264 (libx264) when FFmpeg has it, else MPEG-4 part 2.
// The file is written under a temporary name and renamed at close(), so a crash or an
// exception never leaves a half-written video under the final name.

#include <filesystem>
#include <memory>
#include <string>

#include "core/model/image.h"

namespace s4d {

struct VideoWriterOptions {
  int width = 0, height = 0;      // even numbers (4:2:0 chroma)
  int fpsNum = 30, fpsDen = 1;    // frame rate as a rational: 30000/1001 for 29.97
  int crf = 20;                   // H.264 quality (0 lossless .. 51 worst); used when bitrate == 0
  std::int64_t bitrate = 0;       // bits per second; > 0 selects bitrate mode instead of crf
  int gopSize = 30;               // frames between keyframes
  int maxBFrames = 2;             // B-frames between references (0 = none)
  std::string preset = "medium";  // x264 speed/size trade-off ("ultrafast" ... "veryslow")
  bool faststart = false;         // moov at the front (a second pass over the file at close)
  std::string codec;              // force an FFmpeg encoder by name ("libx264", "mpeg4", ...)
};

class VideoWriter {
 public:
  // Throws InvalidArgument for bad options (odd or zero size, bad fps), FormatError(path,...)
  // when the file or the encoder cannot be opened.
  VideoWriter(const std::filesystem::path& path, const VideoWriterOptions& options);
  ~VideoWriter();  // without close(): the temporary file is deleted
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Appends one frame (shown for 1/fps). The image must have the configured size.
  void write(const ImageRgb8& frame);
  // Flushes the encoder, finishes the file and renames it to its final name.
  void close();

  int framesWritten() const;
  std::string encoderName() const;  // the FFmpeg encoder in use

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace s4d
