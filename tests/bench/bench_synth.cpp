// Synthetic capture generation: a light sequence (what the tests use) and, with
// --benchmark_filter=Default, the default 20 s sequence at full sensor resolution
// (128 x 1024 LiDAR at 20 Hz, 1920 x 1080 video at 30 fps) whose target is < 60 s on 2 cores.

#include <benchmark/benchmark.h>

#include "core/synth/generator.h"
#include "test_support.h"

namespace {

void runCapture(benchmark::State& state, const s4d::synth::SynthOptions& o) {
  s4d::synth::SynthSummary s;
  for (auto _ : state) {
    s4d::test::TempDir dir("bench-synth");
    s4d::NullJobContext job;
    s = s4d::synth::generateCapture(o, dir / "seq", job);
  }
  state.counters["lidar_frames"] = s.lidarFrames;
  state.counters["video_frames"] = s.videoFrames;
  state.counters["MB_on_disk"] = s.bytesOnDisk / 1e6;
  state.counters["lidar_points"] = static_cast<double>(s.lidarPoints);
}

void BM_SynthLight6s(benchmark::State& state) {
  runCapture(state, s4d::synth::lightSynthOptions(6.0));
}
BENCHMARK(BM_SynthLight6s)->Unit(benchmark::kSecond)->Iterations(1);

void BM_SynthDefault20s(benchmark::State& state) {
  s4d::synth::SynthOptions o;  // the real sensors' defaults
  o.seconds = 20;
  runCapture(state, o);
}
BENCHMARK(BM_SynthDefault20s)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
