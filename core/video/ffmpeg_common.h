#pragma once
// INTERNAL to core/video: FFmpeg headers and small RAII helpers. Include only from .cpp files
// of this module so FFmpeg stays out of every public header.

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/display.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <memory>
#include <string>

#include "core/base/log.h"

namespace s4d::ff {

inline std::string errorText(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

struct PacketDeleter {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct FrameDeleter {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct CodecContextDeleter {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct InputDeleter {
  void operator()(AVFormatContext* f) const { avformat_close_input(&f); }
};
struct SwsDeleter {
  void operator()(SwsContext* s) const { sws_freeContext(s); }
};

using PacketPtr = std::unique_ptr<AVPacket, PacketDeleter>;
using FramePtr = std::unique_ptr<AVFrame, FrameDeleter>;
using CodecContextPtr = std::unique_ptr<AVCodecContext, CodecContextDeleter>;
using InputPtr = std::unique_ptr<AVFormatContext, InputDeleter>;
using SwsPtr = std::unique_ptr<SwsContext, SwsDeleter>;

inline PacketPtr makePacket() {
  return PacketPtr(av_packet_alloc());
}
inline FramePtr makeFrame() {
  return FramePtr(av_frame_alloc());
}

// The timestamp a decoded frame carries: its packet's pts, else FFmpeg's best guess.
inline std::int64_t frameTimestamp(const AVFrame* f) {
  return f->pts != AV_NOPTS_VALUE ? f->pts : f->best_effort_timestamp;
}

// FFmpeg's own messages go to our log at debug level (once per process): this module
// reports every problem that matters itself, with the file name, so stderr stays quiet.
inline void routeLogs() {
  static const bool done = [] {
    av_log_set_callback([](void* avcl, int level, const char* fmt, va_list args) {
      if (level > AV_LOG_WARNING || s4d::log::level() > s4d::log::Level::Debug) return;
      char line[1024];
      int prefix = 1;
      av_log_format_line2(avcl, level, fmt, args, line, sizeof line, &prefix);
      std::string text(line);
      while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
      s4d::log::debug("ffmpeg: ", text);
    });
    return true;
  }();
  (void)done;
}

}  // namespace s4d::ff
