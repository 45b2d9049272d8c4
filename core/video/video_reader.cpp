#include "core/video/video_reader.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <system_error>
#include <vector>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/base/log.h"
#include "core/video/ffmpeg_common.h"
#include "core/video/video_index_builder.h"

namespace s4d {
namespace fs = std::filesystem;

constexpr std::size_t kSwsSlack = 64;

struct VideoReader::Impl {
  fs::path path;
  std::string file;
  VideoReaderOptions options;
  ff::InputPtr fmt;
  ff::CodecContextPtr dec;
  ff::PacketPtr pkt = ff::makePacket();
  ff::FramePtr frm = ff::makeFrame();
  ff::SwsPtr sws;
  int stream = -1;
  VideoInfo info;
  VideoIndex index;
  Stats stats;
  int returned = -1;      // display index of the last frame handed out
  int decoded = -1;       // display index of the last frame the decoder produced
  bool needSeek = true;   // decoder state unknown (fresh, after an error or after draining)
  bool draining = false;  // the demuxer hit the end and the decoder got its flush packet
  bool checkLanding = false;
  std::int64_t landingPts = 0;  // pts of the keyframe packet the seek must reach
  // Decode-order ranges [from, until) whose pictures may show concealed damage: from a
  // packet that failed (or a frame flagged damaged) to the next keyframe decoded cleanly.
  struct Taint {
    int from, until;
  };
  std::vector<Taint> taints;
  std::vector<int> cleanKeys;  // decode order of keyframes sent without error since the seek

  int decodeOrderOfPts(std::int64_t pts) const {
    const int i = index.findByMatchPts(pts);
    return i < 0 ? -1 : index.frames[i].decodeOrder;
  }
  void markDamaged(int decodeOrder) {
    if (decodeOrder < 0 || isTainted(decodeOrder)) return;
    // Damage reported late (reordered output) ends at a keyframe that was already sent.
    const auto k = std::upper_bound(cleanKeys.begin(), cleanKeys.end(), decodeOrder);
    taints.push_back({decodeOrder, k == cleanKeys.end() ? INT_MAX : *k});
  }
  void markCleanKey(int decodeOrder) {
    if (decodeOrder < 0) return;
    if (cleanKeys.empty() || decodeOrder > cleanKeys.back()) cleanKeys.push_back(decodeOrder);
    for (auto& t : taints)
      if (t.until == INT_MAX && decodeOrder > t.from) t.until = decodeOrder;
  }
  bool isTainted(int decodeOrder) const {
    for (const auto& t : taints)
      if (decodeOrder >= t.from && decodeOrder < t.until) return true;
    return false;
  }

  void open();
  void loadOrBuildIndex();
  void fillInfo();
  void seekTo(int keyFrame);
  bool receive();  // one decoded frame into frm; false at the true end of the stream
  ImageRgb8 decodeTo(int target, int outW, int outH);
  ImageRgb8 convert(int outW, int outH);
};

void VideoReader::Impl::open() {
  ff::routeLogs();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw FormatError(file, "file does not exist");
  requireRegularFile(path);  // a folder or a FIFO: named, never handed to FFmpeg (which blocks)
  AVFormatContext* raw = nullptr;
  int ret = avformat_open_input(&raw, file.c_str(), nullptr, nullptr);
  if (ret < 0) throw FormatError(file, "cannot open as a video: " + ff::errorText(ret));
  fmt.reset(raw);
  ret = avformat_find_stream_info(fmt.get(), nullptr);
  if (ret < 0) throw FormatError(file, "cannot read the stream layout: " + ff::errorText(ret));
  const AVCodec* codec = nullptr;
  stream = av_find_best_stream(fmt.get(), AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
  if (stream == AVERROR_DECODER_NOT_FOUND)
    throw FormatError(file, "no decoder for its video codec");
  if (stream < 0) throw FormatError(file, "has no video stream");
  AVStream* st = fmt->streams[stream];
  if (st->codecpar->width <= 0 || st->codecpar->height <= 0)
    throw FormatError(file, "the video stream has no picture size (corrupt header?)");
  dec.reset(avcodec_alloc_context3(codec));
  avcodec_parameters_to_context(dec.get(), st->codecpar);
  dec->pkt_timebase = st->time_base;
  dec->thread_count = options.decoderThreads;
  dec->thread_type = options.frameThreading ? FF_THREAD_FRAME | FF_THREAD_SLICE : FF_THREAD_SLICE;
  ret = avcodec_open2(dec.get(), codec, nullptr);
  if (ret < 0) throw FormatError(file, "cannot open the video decoder: " + ff::errorText(ret));
  for (unsigned i = 0; i < fmt->nb_streams; ++i)
    if (static_cast<int>(i) != stream) fmt->streams[i]->discard = AVDISCARD_ALL;
  loadOrBuildIndex();
  fillInfo();
}

void VideoReader::Impl::loadOrBuildIndex() {
  std::error_code ec;
  const std::uint64_t size = fs::file_size(path, ec);
  const std::int64_t mtime = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                 fs::last_write_time(path, ec).time_since_epoch())
                                 .count();
  if (!options.indexCache.empty() && index.load(options.indexCache, size, mtime)) {
    AVStream* st = fmt->streams[stream];
    if (index.timeBaseNum == st->time_base.num && index.timeBaseDen == st->time_base.den) {
      info.indexFromCache = true;
      return;
    }
  }
  NullJobContext noJob;
  index = video_detail::buildVideoIndex(fmt.get(), dec.get(), stream, file,
                                        options.job ? *options.job : noJob);
  if (index.frames.empty()) throw FormatError(file, "the video stream has no frames");
  if (!options.indexCache.empty()) {
    try {
      index.save(options.indexCache, size, mtime);
    } catch (const Error& e) {
      log::warning("video index cache not written: ", e.what());  // a cache is optional
    }
  }
}

void VideoReader::Impl::fillInfo() {
  AVStream* st = fmt->streams[stream];
  info.width = st->codecpar->width;
  info.height = st->codecpar->height;
  info.frameCount = index.frameCount();
  info.codec = avcodec_get_name(st->codecpar->codec_id);
  info.streamIndex = stream;
  info.indexSource = index.source;
  const int n = index.frameCount();
  const double span = n > 1 ? index.seconds(n - 1) : 0.0;
  if (n > 1 && span > 0) {
    info.fps = (n - 1) / span;
  } else {
    const AVRational r = st->avg_frame_rate.num > 0 ? st->avg_frame_rate : st->r_frame_rate;
    info.fps = r.num > 0 && r.den > 0 ? av_q2d(r) : 0.0;
  }
  info.durationSeconds = span + (info.fps > 0 ? 1.0 / info.fps : 0.0);
  for (unsigned i = 0; i < fmt->nb_streams; ++i)
    if (fmt->streams[i]->codecpar->codec_type == AVMEDIA_TYPE_AUDIO) info.hasAudio = true;
  std::size_t sdSize = 0;
  const auto* matrix = av_stream_get_side_data(st, AV_PKT_DATA_DISPLAYMATRIX, &sdSize);
  if (matrix && sdSize >= 9 * sizeof(std::int32_t)) {
    const double ccw = av_display_rotation_get(reinterpret_cast<const std::int32_t*>(matrix));
    if (std::isfinite(ccw)) {
      double cw = std::fmod(-ccw, 360.0);
      if (cw < 0) cw += 360.0;
      info.rotationDegrees = std::round(cw * 1000) / 1000;
    }
  }
}

void VideoReader::Impl::seekTo(int keyFrame) {
  const std::int64_t ts = index.frames[keyFrame].seekTs;
  int ret = av_seek_frame(fmt.get(), stream, ts, AVSEEK_FLAG_BACKWARD);
  if (ret < 0) ret = avformat_seek_file(fmt.get(), stream, INT64_MIN, ts, ts, 0);
  if (ret < 0) throw FormatError(file, "cannot seek in the video: " + ff::errorText(ret));
  avcodec_flush_buffers(dec.get());
  ++stats.seeks;
  needSeek = false;
  draining = false;
  decoded = -1;
  taints.clear();
  cleanKeys.clear();
  checkLanding = true;
  landingPts = index.frames[keyFrame].matchPts;
}

bool VideoReader::Impl::receive() {
  for (;;) {
    const int ret = avcodec_receive_frame(dec.get(), frm.get());
    if (ret >= 0) {
      ++stats.decodedFrames;
      return true;
    }
    if (ret == AVERROR_EOF) return false;
    if (ret != AVERROR(EAGAIN)) {
      ++stats.decodeErrors;
      log::warning(file, ": decoder error: ", ff::errorText(ret));
      continue;
    }
    if (draining) return false;
    // The decoder wants input: feed the next packet of our stream.
    const int rd = av_read_frame(fmt.get(), pkt.get());
    if (rd < 0) {
      if (rd != AVERROR_EOF) log::warning(file, ": stopped reading: ", ff::errorText(rd));
      draining = true;
      avcodec_send_packet(dec.get(), nullptr);
      continue;
    }
    if (pkt->stream_index != stream) {
      av_packet_unref(pkt.get());
      continue;
    }
    if (checkLanding) {
      checkLanding = false;
      // Packet pts are unique within the index, so a later keyframe has a larger one (the
      // decode-scan case keeps decode times there, which also grow with decode order).
      if (pkt->pts != AV_NOPTS_VALUE && pkt->pts > landingPts) {
        av_packet_unref(pkt.get());
        // The demuxer landed after the keyframe we need: start from the first packet.
        log::warning(file, ": seek landed after the keyframe; decoding from the start");
        const int r =
            av_seek_frame(fmt.get(), stream, index.frames[0].seekTs, AVSEEK_FLAG_BACKWARD);
        if (r < 0) throw FormatError(file, "cannot seek to the start: " + ff::errorText(r));
        avcodec_flush_buffers(dec.get());
        continue;
      }
    }
    const int sent = avcodec_send_packet(dec.get(), pkt.get());
    const int order = decodeOrderOfPts(pkt->pts);
    const bool key = (pkt->flags & AV_PKT_FLAG_KEY) != 0;
    av_packet_unref(pkt.get());
    if (sent < 0 && sent != AVERROR(EAGAIN)) {
      ++stats.decodeErrors;
      markDamaged(order);
      log::warning(file, ": corrupt video packet skipped: ", ff::errorText(sent));
    } else if (key) {
      markCleanKey(order);
    }
  }
}

ImageRgb8 VideoReader::Impl::decodeTo(int target, int outW, int outH) {
  const int n = index.frameCount();
  if (target < 0 || target >= n)
    throw InvalidArgument(file + ": frame " + std::to_string(target) + " is out of range (the " +
                          "video has " + std::to_string(n) + " frames)");
  if (outW < 0 || outH < 0) throw InvalidArgument(file + ": negative output size requested");
  const auto& want = index.frames[target];
  // Decoding on from where we are is always correct; it is chosen when it needs no more
  // frames than a seek to the target's keyframe would (stepping never re-seeks).
  const bool forward = !needSeek && decoded >= 0 && target > decoded &&
                       target - decoded <= target - want.keyFrame + 1;
  if (!forward) seekTo(want.keyFrame);
  bool decoderIntact = false;
  try {
    while (receive()) {
      const int got = index.findByMatchPts(ff::frameTimestamp(frm.get()));
      if (got < 0) {
        av_frame_unref(frm.get());  // not a frame of the index (discarded by an edit list)
        continue;
      }
      decoded = got;
      const int order = index.frames[got].decodeOrder;
      if ((frm->flags & AV_FRAME_FLAG_CORRUPT) || frm->decode_error_flags != 0) markDamaged(order);
      if (got == target) {
        const bool damaged = isTainted(order);
        if (damaged && !options.acceptDamagedFrames) {
          av_frame_unref(frm.get());
          returned = target;     // nextFrame() moves on past it
          decoderIntact = true;  // the decoder is fine and positioned after the target
          throw FormatError(file, "frame " + std::to_string(target) +
                                      " is damaged: the decoder had to conceal corrupt or "
                                      "missing data");
        }
        if (damaged) log::warning(file, ": frame ", target, " is damaged (errors concealed)");
        ImageRgb8 image = convert(outW, outH);
        av_frame_unref(frm.get());
        returned = target;
        return image;
      }
      av_frame_unref(frm.get());
      if (got > target)
        throw FormatError(file, "frame " + std::to_string(target) +
                                    " could not be decoded (the decoder went on to frame " +
                                    std::to_string(got) + "): the video data is corrupt");
    }
  } catch (...) {
    if (!decoderIntact) needSeek = true;
    throw;
  }
  needSeek = true;
  throw FormatError(file, "frame " + std::to_string(target) +
                              " is missing: the stream ended before it (truncated or corrupt)");
}

ImageRgb8 VideoReader::Impl::convert(int outW, int outH) {
  const int w = outW > 0 ? outW : frm->width;
  const int h = outH > 0 ? outH : frm->height;
  if (frm->width <= 0 || frm->height <= 0)
    throw FormatError(file, "decoded frame has no picture size");
  SwsContext* ctx = sws_getCachedContext(sws.release(), frm->width, frm->height,
                                         static_cast<AVPixelFormat>(frm->format), w, h,
                                         AV_PIX_FMT_RGB24, SWS_BILINEAR, nullptr, nullptr, nullptr);
  sws.reset(ctx);
  if (!ctx) throw FormatError(file, "cannot convert the decoded pixel format to RGB");
  // Honour the stream's matrix and range, so HD video is not shown with SD colours.
  const int space =
      frm->colorspace == AVCOL_SPC_BT709 ? SWS_CS_ITU709
      : frm->colorspace == AVCOL_SPC_BT2020_NCL || frm->colorspace == AVCOL_SPC_BT2020_CL
          ? SWS_CS_BT2020
          : SWS_CS_DEFAULT;
  const int fullRange = frm->color_range == AVCOL_RANGE_JPEG ||
                        frm->format == AV_PIX_FMT_YUVJ420P || frm->format == AV_PIX_FMT_YUVJ422P ||
                        frm->format == AV_PIX_FMT_YUVJ444P;
  sws_setColorspaceDetails(ctx, sws_getCoefficients(space), fullRange,
                           sws_getCoefficients(SWS_CS_DEFAULT), 1, 0, 1 << 16, 1 << 16);
  ImageRgb8 image;
  image.width = w;
  image.height = h;
  // swscale's packed-RGB writers may store a few bytes past the last pixel: give them room,
  // then shrink (the allocation stays, no copy).
  const std::size_t bytes = static_cast<std::size_t>(3) * w * h;
  image.pixels.resize(bytes + kSwsSlack);
  std::uint8_t* dst[4] = {image.pixels.data(), nullptr, nullptr, nullptr};
  int dstStride[4] = {3 * w, 0, 0, 0};
  sws_scale(ctx, frm->data, frm->linesize, 0, frm->height, dst, dstStride);
  image.pixels.resize(bytes);
  return image;
}

VideoReader::VideoReader(const fs::path& path, const VideoReaderOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->file = path.string();
  impl_->options = options;
  impl_->open();
}

VideoReader::~VideoReader() = default;
VideoReader::VideoReader(VideoReader&&) noexcept = default;
VideoReader& VideoReader::operator=(VideoReader&&) noexcept = default;

const fs::path& VideoReader::path() const {
  return impl_->path;
}
const VideoInfo& VideoReader::info() const {
  return impl_->info;
}
const VideoIndex& VideoReader::index() const {
  return impl_->index;
}

double VideoReader::frameTime(int index) const {
  if (index < 0 || index >= impl_->index.frameCount())
    throw InvalidArgument(impl_->file + ": frame " + std::to_string(index) + " is out of range");
  return impl_->index.seconds(index);
}

int VideoReader::frameIndexAt(double seconds) const {
  return impl_->index.frameIndexAt(seconds);
}

ImageRgb8 VideoReader::frame(int index, int outWidth, int outHeight) {
  return impl_->decodeTo(index, outWidth, outHeight);
}

ImageRgb8 VideoReader::nextFrame(int outWidth, int outHeight) {
  return impl_->decodeTo(impl_->returned + 1, outWidth, outHeight);
}

int VideoReader::position() const {
  return impl_->returned;
}
VideoReader::Stats VideoReader::stats() const {
  return impl_->stats;
}

}  // namespace s4d
