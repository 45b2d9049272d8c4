#pragma once
// INTERNAL to core/video: builds a VideoIndex from an opened FFmpeg demuxer. Three ways, from
// cheapest to dearest: the MP4 sample table (nothing read), a packet scan (nothing decoded),
// a decode scan (for streams whose timestamps cannot order the frames).

#include <string>

#include "core/base/job.h"
#include "core/video/video_index.h"

struct AVFormatContext;
struct AVCodecContext;

namespace s4d::video_detail {

// Chooses the cheapest method that yields a trustworthy index. The demuxer is left at an
// unspecified position and the decoder flushed: the caller seeks before decoding. Scans
// report progress to `job` and stop with Cancelled when it is cancelled.
VideoIndex buildVideoIndex(AVFormatContext* fmt, AVCodecContext* dec, int stream,
                           const std::string& file, JobContext& job);

}  // namespace s4d::video_detail
