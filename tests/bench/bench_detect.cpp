// People detection (HOG) per frame at the real clips' sizes, and BVH to SMPL conversion.
#include <benchmark/benchmark.h>

#include "core/detect/hog_person_detector.h"
#include "core/formats/bvh.h"
#include "core/mocap/bvh_to_smpl.h"
#include "core/video/video_reader.h"
#include "test_support.h"

namespace {

using namespace s4d;

const ImageRgb8& frameOf(const std::string& clip) {
  static std::map<std::string, ImageRgb8> cache;
  auto it = cache.find(clip);
  if (it == cache.end()) {
    VideoReader video(test::sharedTestData() / "video" / clip);
    it = cache.emplace(clip, video.frame(video.frameCount() / 2)).first;
  }
  return it->second;
}

// args: image scale in percent.
void BM_HogPortrait1080(benchmark::State& state) {
  const ImageRgb8& image = frameOf("mmhuman3d_single_person_demo.mp4");
  detect::HogDetectorOptions o;
  o.imageScale = state.range(0) / 100.0;
  detect::HogPersonDetector hog(o);
  std::size_t boxes = 0;
  for (auto _ : state) boxes += hog.detect(image).size();
  state.counters["frames/s"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["boxes"] = double(boxes) / double(state.iterations());
}
BENCHMARK(BM_HogPortrait1080)->Arg(25)->Arg(50)->Unit(benchmark::kMillisecond);

void BM_HogStreet540(benchmark::State& state) {
  const ImageRgb8& image = frameOf("mmpose_demo.mp4");
  detect::HogPersonDetector hog;
  std::size_t boxes = 0;
  for (auto _ : state) boxes += hog.detect(image).size();
  state.counters["frames/s"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["boxes"] = double(boxes) / double(state.iterations());
}
BENCHMARK(BM_HogStreet540)->Unit(benchmark::kMillisecond);

void BM_BvhToSmplCmu(benchmark::State& state) {
  const BvhMotion bvh = readBvh(test::sharedTestData() / "bvh" / "cmu_01_01.bvh");
  mocap::BvhToSmplOptions o;
  o.unitScale = 0;
  for (auto _ : state) benchmark::DoNotOptimize(mocap::convertBvhToSmpl(bvh, "cmu", o));
  state.counters["frames/s"] =
      benchmark::Counter(double(state.iterations()) * bvh.frameCount, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BvhToSmplCmu)->Unit(benchmark::kMillisecond);

}  // namespace
