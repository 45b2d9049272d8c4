#include "core/video/video_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <system_error>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/base/log.h"
#include "core/video/ffmpeg_common.h"

namespace s4d {
namespace fs = std::filesystem;

namespace {

struct OutputDeleter {
  void operator()(AVFormatContext* oc) const {
    if (oc->pb) avio_closep(&oc->pb);
    avformat_free_context(oc);
  }
};

const AVCodec* chooseEncoder(const VideoWriterOptions& o) {
  if (!o.codec.empty()) {
    const AVCodec* c = avcodec_find_encoder_by_name(o.codec.c_str());
    if (!c) throw InvalidArgument("video encoder '" + o.codec + "' is not available in FFmpeg");
    return c;
  }
  if (const AVCodec* c = avcodec_find_encoder_by_name("libx264")) return c;
  return avcodec_find_encoder(AV_CODEC_ID_MPEG4);
}

}  // namespace

struct VideoWriter::Impl {
  fs::path path, tmp;
  std::string file;
  VideoWriterOptions options;
  std::unique_ptr<AVFormatContext, OutputDeleter> oc;
  ff::CodecContextPtr enc;
  ff::FramePtr frame = ff::makeFrame();
  ff::PacketPtr pkt = ff::makePacket();
  ff::SwsPtr sws;
  AVStream* stream = nullptr;
  int written = 0;
  bool closed = false;

  void open();
  void drain();
  [[noreturn]] void fail(const std::string& what, int code) {
    throw FormatError(file, what + ": " + ff::errorText(code));
  }
};

void VideoWriter::Impl::open() {
  const auto& o = options;
  if (o.width <= 0 || o.height <= 0 || o.width % 2 || o.height % 2)
    throw InvalidArgument("video size must be positive and even, not " + std::to_string(o.width) +
                          "x" + std::to_string(o.height));
  if (o.fpsNum <= 0 || o.fpsDen <= 0) throw InvalidArgument("video frame rate must be positive");
  if (o.crf < 0 || o.crf > 51) throw InvalidArgument("crf must be in 0..51");
  if (o.gopSize <= 0 || o.maxBFrames < 0) throw InvalidArgument("bad GOP size or B-frame count");
  ff::routeLogs();
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  tmp = path.parent_path() / (path.filename().string() + ".part-" + std::to_string(::getpid()));

  AVFormatContext* raw = nullptr;
  int ret = avformat_alloc_output_context2(&raw, nullptr, "mp4", tmp.c_str());
  if (ret < 0 || !raw) fail("cannot create an MP4 muxer", ret);
  oc.reset(raw);
  const AVCodec* codec = chooseEncoder(o);
  if (!codec) throw FormatError(file, "FFmpeg has neither libx264 nor an MPEG-4 encoder");
  stream = avformat_new_stream(oc.get(), nullptr);
  enc.reset(avcodec_alloc_context3(codec));
  enc->width = o.width;
  enc->height = o.height;
  enc->pix_fmt = AV_PIX_FMT_YUV420P;
  enc->time_base = AVRational{o.fpsDen, o.fpsNum};
  enc->framerate = AVRational{o.fpsNum, o.fpsDen};
  enc->gop_size = o.gopSize;
  enc->max_b_frames = o.maxBFrames;
  enc->color_range = AVCOL_RANGE_MPEG;
  const bool x264 = std::string(codec->name).find("264") != std::string::npos;
  if (o.bitrate > 0) {
    enc->bit_rate = o.bitrate;
  } else if (x264) {
    av_opt_set_int(enc->priv_data, "crf", o.crf, 0);
  } else {
    // MPEG-4 part 2 has no crf: a fixed quantiser of similar quality.
    enc->flags |= AV_CODEC_FLAG_QSCALE;
    enc->global_quality = FF_QP2LAMBDA * std::clamp(o.crf / 6, 2, 31);
  }
  if (x264) {
    av_opt_set(enc->priv_data, "preset", o.preset.c_str(), 0);
    // A fixed GOP: keyframes exactly every gopSize frames, as the capture pipeline expects.
    // x264's macroblock-tree rate control reads uninitialised padding when a side is not a
    // multiple of 16 (1080 is not): the same frames then gave other bytes on every run.
    const bool padded = o.width % 16 != 0 || o.height % 16 != 0;
    av_opt_set(enc->priv_data, "x264-params", padded ? "scenecut=0:mbtree=0" : "scenecut=0", 0);
  }
  if (oc->oformat->flags & AVFMT_GLOBALHEADER) enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  ret = avcodec_open2(enc.get(), codec, nullptr);
  if (ret < 0) fail(std::string("cannot open the encoder ") + codec->name, ret);
  avcodec_parameters_from_context(stream->codecpar, enc.get());
  stream->time_base = enc->time_base;
  stream->avg_frame_rate = enc->framerate;
  ret = avio_open(&oc->pb, tmp.c_str(), AVIO_FLAG_WRITE);
  if (ret < 0) fail("cannot create the file", ret);
  AVDictionary* opts = nullptr;
  if (o.faststart) av_dict_set(&opts, "movflags", "+faststart", 0);
  ret = avformat_write_header(oc.get(), &opts);
  av_dict_free(&opts);
  if (ret < 0) fail("cannot write the MP4 header", ret);

  frame->format = enc->pix_fmt;
  frame->width = o.width;
  frame->height = o.height;
  ret = av_frame_get_buffer(frame.get(), 0);
  if (ret < 0) fail("cannot allocate a frame", ret);
  sws.reset(sws_getContext(o.width, o.height, AV_PIX_FMT_RGB24, o.width, o.height,
                           AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr));
  if (!sws) throw FormatError(file, "cannot set up RGB to YUV conversion");
}

void VideoWriter::Impl::drain() {
  for (;;) {
    const int ret = avcodec_receive_packet(enc.get(), pkt.get());
    if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF) return;
    if (ret < 0) fail("encoding failed", ret);
    av_packet_rescale_ts(pkt.get(), enc->time_base, stream->time_base);
    pkt->stream_index = stream->index;
    const int w = av_interleaved_write_frame(oc.get(), pkt.get());
    av_packet_unref(pkt.get());
    if (w < 0) fail("cannot write video data", w);
  }
}

VideoWriter::VideoWriter(const fs::path& path, const VideoWriterOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->file = path.string();
  impl_->options = options;
  try {
    impl_->open();
  } catch (...) {
    impl_->oc.reset();
    std::error_code ec;
    if (!impl_->tmp.empty()) fs::remove(impl_->tmp, ec);
    throw;
  }
}

VideoWriter::~VideoWriter() {
  if (!impl_ || impl_->closed) return;
  impl_->oc.reset();
  std::error_code ec;
  fs::remove(impl_->tmp, ec);
}

void VideoWriter::write(const ImageRgb8& image) {
  auto& d = *impl_;
  if (d.closed) throw InvalidArgument(d.file + ": write after close");
  if (image.width != d.options.width || image.height != d.options.height ||
      image.pixels.size() != static_cast<std::size_t>(3) * image.width * image.height)
    throw InvalidArgument(d.file + ": frame is " + std::to_string(image.width) + "x" +
                          std::to_string(image.height) + ", the video is " +
                          std::to_string(d.options.width) + "x" + std::to_string(d.options.height));
  int ret = av_frame_make_writable(d.frame.get());
  if (ret < 0) d.fail("cannot reuse the frame buffer", ret);
  const std::uint8_t* src[4] = {image.pixels.data(), nullptr, nullptr, nullptr};
  const int srcStride[4] = {3 * image.width, 0, 0, 0};
  sws_scale(d.sws.get(), src, srcStride, 0, image.height, d.frame->data, d.frame->linesize);
  d.frame->pts = d.written;
  ret = avcodec_send_frame(d.enc.get(), d.frame.get());
  if (ret < 0) d.fail("encoding failed", ret);
  ++d.written;
  d.drain();
}

void VideoWriter::close() {
  auto& d = *impl_;
  if (d.closed) return;
  int ret = avcodec_send_frame(d.enc.get(), nullptr);
  if (ret < 0) d.fail("flushing the encoder failed", ret);
  d.drain();
  ret = av_write_trailer(d.oc.get());
  if (ret < 0) d.fail("cannot finish the MP4 file", ret);
  ret = avio_closep(&d.oc->pb);
  if (ret < 0) d.fail("cannot close the file", ret);
  d.oc.reset();
  // FFmpeg closed the file without fsync: sync it so the rename never exposes a file whose
  // data is still only in the page cache.
  const int fd = ::open(d.tmp.c_str(), O_RDONLY | O_CLOEXEC);
  const bool synced = fd >= 0 && ::fsync(fd) == 0;
  if (fd >= 0) ::close(fd);
  if (!synced) throw FormatError(d.file, "cannot flush the finished video to disk");
  std::error_code ec;
  fs::rename(d.tmp, d.path, ec);
  if (ec) throw FormatError(d.file, "cannot move the finished video into place: " + ec.message());
  syncDirectory(d.path.has_parent_path() ? d.path.parent_path() : fs::path("."));
  d.closed = true;
}

int VideoWriter::framesWritten() const {
  return impl_->written;
}
std::string VideoWriter::encoderName() const {
  return impl_->enc->codec->name;
}

}  // namespace s4d
