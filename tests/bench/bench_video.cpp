// Video figures on a generated 1080p H.264 video (GOP 30, 2 B-frames, 240 frames), each
// frame carrying its index as 12 white/black boxes along the top edge:
//  - open + index build (and the same for a 54,000-frame = 30-minute stream copy of it),
//  - exact seek to random frames (median), step forward (median),
//  - OpenCV's VideoCapture positioned with CAP_PROP_POS_FRAMES (time and hit rate),
//  - the floor: raw libavcodec decode from the previous keyframe to the target, no RGB.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <opencv2/videoio.hpp>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

#include "core/base/log.h"
#include "core/video/video_reader.h"
#include "test_support.h"

namespace {
using namespace s4d;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kFrames = 240;
constexpr int kLoops = 225;  // 225 x 240 = 54,000 frames = 30 minutes at 30 fps
constexpr int kBits = 12, kBox = 40;

fs::path benchDir() {
  return fs::path(S4D_BINARY_DIR) / "bench-data" / "video";
}

// Boxes along the top edge: box b is white when bit b of the frame number is set.
std::string patternBoxes() {
  std::string f;
  for (int b = 0; b < kBits; ++b)
    f += (b ? "," : "") + std::string("drawbox=x=") + std::to_string(b * kBox) +
         ":y=0:w=" + std::to_string(kBox) + ":h=" + std::to_string(kBox) +
         ":color=white:t=fill:enable='mod(floor(n/" + std::to_string(1 << b) + ")\\,2)'";
  return "drawbox=x=0:y=0:w=" + std::to_string(kBits * kBox) + ":h=" + std::to_string(kBox) +
         ":color=black:t=fill," + f;
}

void ensure(const fs::path& file, const std::string& ffmpegArgs) {
  if (fs::exists(file)) return;
  fs::create_directories(file.parent_path());
  const fs::path tmp = file.string() + ".tmp.mp4";
  const auto r = test::runCommand("ffmpeg -nostdin -hide_banner -loglevel error -y " + ffmpegArgs +
                                  " '" + tmp.string() + "'");
  if (r.exitCode != 0) throw std::runtime_error("ffmpeg failed: " + r.output);
  fs::rename(tmp, file);
}

fs::path shortVideo() {
  const fs::path f = benchDir() / "gop30_1080p_240.mp4";
  ensure(f, "-f lavfi -i testsrc2=size=1920x1080:rate=30 -frames:v " + std::to_string(kFrames) +
                " -vf \"" + patternBoxes() + "\" -c:v libx264 -preset veryfast -b:v 6M -g 30 " +
                "-bf 2 -x264-params scenecut=0 -pix_fmt yuv420p");
  return f;
}

// 30 minutes, made cheaply: a low-bitrate encode of the same clip, stream-copied 225 times.
fs::path longVideo() {
  const fs::path clip = benchDir() / "gop30_1080p_240_lowrate.mp4";
  ensure(clip, "-f lavfi -i testsrc2=size=1920x1080:rate=30 -frames:v " + std::to_string(kFrames) +
                   " -c:v libx264 -preset ultrafast -b:v 400k -g 30 -bf 2 -x264-params "
                   "scenecut=0 -pix_fmt yuv420p");
  const fs::path f = benchDir() / "gop30_1080p_54000.mp4";
  ensure(f, "-stream_loop " + std::to_string(kLoops - 1) + " -i '" + clip.string() + "' -c copy");
  return f;
}

int readBoxes(const std::uint8_t* rgbOrBgr, int stride) {
  int v = 0;
  for (int b = 0; b < kBits; ++b) {
    const std::uint8_t* p = rgbOrBgr + stride * (kBox / 2) + 3 * (b * kBox + kBox / 2);
    if (p[1] > 128) v |= 1 << b;
  }
  return v;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double ms(Clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

void BM_OpenAndIndex240(benchmark::State& state) {
  log::setLevel(log::Level::Warning);
  const auto file = shortVideo();
  for (auto _ : state) {
    VideoReader reader(file);
    benchmark::DoNotOptimize(reader.frameCount());
  }
  state.counters["frames"] = VideoReader(file).frameCount();
}
BENCHMARK(BM_OpenAndIndex240)->Unit(benchmark::kMillisecond);

void BM_OpenAndIndex30Minutes(benchmark::State& state) {
  log::setLevel(log::Level::Warning);
  const auto file = longVideo();
  int frames = 0;
  for (auto _ : state) {
    VideoReader reader(file);
    frames = reader.frameCount();
  }
  state.counters["frames"] = frames;
  state.counters["MB"] = fs::file_size(file) / 1e6;
}
BENCHMARK(BM_OpenAndIndex30Minutes)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_OpenWithIndexCache30Minutes(benchmark::State& state) {
  log::setLevel(log::Level::Warning);
  const auto file = longVideo();
  VideoReaderOptions o;
  o.indexCache = benchDir() / "long.s4dvidx";
  fs::remove(o.indexCache);
  VideoReader first(file, o);  // writes the cache
  for (auto _ : state) {
    VideoReader reader(file, o);
    if (!reader.info().indexFromCache) state.SkipWithError("cache not used");
  }
}
BENCHMARK(BM_OpenWithIndexCache30Minutes)->Unit(benchmark::kMillisecond)->Iterations(3);

// Arg: 0 = slice threads only, 1 = frame threading on 2 threads (the default).
VideoReaderOptions threading(const benchmark::State& state) {
  VideoReaderOptions o;
  o.frameThreading = state.range(0) != 0;
  return o;
}

void BM_ExactSeekRandom(benchmark::State& state) {
  log::setLevel(log::Level::Warning);
  VideoReader reader(shortVideo(), threading(state));
  std::mt19937 rng(1);
  std::vector<double> times;
  int wrong = 0;
  for (auto _ : state) {
    const int target = static_cast<int>(rng() % kFrames);
    const auto t0 = Clock::now();
    const ImageRgb8 image = reader.frame(target);
    times.push_back(ms(Clock::now() - t0));
    wrong += readBoxes(image.pixels.data(), 3 * image.width) != target;
    // Next target from a fresh position, as a user jumping around the timeline.
  }
  state.counters["median_ms"] = median(times);
  state.counters["wrong"] = wrong;
  state.counters["decoded_per_request"] =
      static_cast<double>(reader.stats().decodedFrames) / std::max<long>(1, state.iterations());
}
BENCHMARK(BM_ExactSeekRandom)->Unit(benchmark::kMillisecond)->Iterations(40)->Arg(0)->Arg(1);

void BM_StepForward(benchmark::State& state) {
  log::setLevel(log::Level::Warning);
  VideoReader reader(shortVideo(), threading(state));
  reader.frame(0);
  std::vector<double> times;
  int wrong = 0;
  for (auto _ : state) {
    if (reader.position() + 1 >= kFrames) {
      state.PauseTiming();
      reader.frame(0);
      state.ResumeTiming();
    }
    const auto t0 = Clock::now();
    const ImageRgb8 image = reader.nextFrame();
    times.push_back(ms(Clock::now() - t0));
    wrong += readBoxes(image.pixels.data(), 3 * image.width) != reader.position();
  }
  state.counters["median_ms"] = median(times);
  state.counters["wrong"] = wrong;
}
BENCHMARK(BM_StepForward)->Unit(benchmark::kMillisecond)->Iterations(200)->Arg(0)->Arg(1);

void BM_OpenCvPosFramesSeek(benchmark::State& state) {
  cv::VideoCapture cap(shortVideo().string(), cv::CAP_FFMPEG);
  if (!cap.isOpened()) {
    state.SkipWithError("OpenCV cannot open the video");
    return;
  }
  std::mt19937 rng(1);
  std::vector<double> times;
  int wrong = 0, asked = 0;
  cv::Mat bgr;
  for (auto _ : state) {
    const int target = static_cast<int>(rng() % kFrames);
    const auto t0 = Clock::now();
    cap.set(cv::CAP_PROP_POS_FRAMES, target);
    const bool ok = cap.read(bgr);
    times.push_back(ms(Clock::now() - t0));
    ++asked;
    wrong += !ok || readBoxes(bgr.data, static_cast<int>(bgr.step)) != target;
  }
  state.counters["median_ms"] = median(times);
  state.counters["wrong_frame_rate"] = asked ? static_cast<double>(wrong) / asked : 0;
}
BENCHMARK(BM_OpenCvPosFramesSeek)->Unit(benchmark::kMillisecond)->Iterations(40);

// The floor of an exact seek: seek to the previous keyframe and decode up to the target,
// with libavcodec alone (no index lookups, no RGB conversion).
void BM_FloorDecodeFromKeyframe(benchmark::State& state) {
  log::setLevel(log::Level::Warning);
  const auto file = shortVideo();
  const VideoIndex index = VideoReader(file).index();
  AVFormatContext* fmt = nullptr;
  avformat_open_input(&fmt, file.c_str(), nullptr, nullptr);
  avformat_find_stream_info(fmt, nullptr);
  const AVCodec* codec = nullptr;
  const int s = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
  AVCodecContext* dec = avcodec_alloc_context3(codec);
  avcodec_parameters_to_context(dec, fmt->streams[s]->codecpar);
  dec->thread_count = 2;
  dec->thread_type = FF_THREAD_SLICE;
  avcodec_open2(dec, codec, nullptr);
  AVPacket* pkt = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  std::mt19937 rng(1);
  std::vector<double> times;
  for (auto _ : state) {
    const auto& want = index.frames[rng() % kFrames];
    const auto t0 = Clock::now();
    av_seek_frame(fmt, s, index.frames[want.keyFrame].seekTs, AVSEEK_FLAG_BACKWARD);
    avcodec_flush_buffers(dec);
    bool done = false;
    while (!done && av_read_frame(fmt, pkt) >= 0) {
      if (pkt->stream_index == s) avcodec_send_packet(dec, pkt);
      av_packet_unref(pkt);
      while (!done && avcodec_receive_frame(dec, frame) >= 0) done = frame->pts == want.matchPts;
    }
    times.push_back(ms(Clock::now() - t0));
  }
  state.counters["median_ms"] = median(times);
  av_frame_free(&frame);
  av_packet_free(&pkt);
  avcodec_free_context(&dec);
  avformat_close_input(&fmt);
}
BENCHMARK(BM_FloorDecodeFromKeyframe)->Unit(benchmark::kMillisecond)->Iterations(40);

}  // namespace
