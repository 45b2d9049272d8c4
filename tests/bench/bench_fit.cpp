// Joint fit speed on a generated capture (light generator settings, 11 s = 220 LiDAR frames):
// one segment of k = 50 / 100 / 200 frames at default options (body pose of the legs and
// spine), k = 100 with the root only and with all 23 joints, and the ICP baseline on 100
// frames. Budget: a 100-frame segment in under 5 s on 2 cores.

#include <benchmark/benchmark.h>

#include <memory>

#include "core/fit/fit_input.h"
#include "core/fit/icp_baseline.h"
#include "core/fit/segment_fitter.h"
#include "core/synth/generator.h"
#include "test_support.h"

namespace {

using namespace s4d;

const fit::FitInput& input() {
  static std::unique_ptr<test::TempDir> dir;
  static fit::FitInput in;
  if (!dir) {
    dir = std::make_unique<test::TempDir>("benchfit");
    NullJobContext job;
    synth::generateCapture(synth::lightSynthOptions(11), dir->path(), job);
    in = fit::loadFitInput(dir->path(), {}, job);
  }
  return in;
}

void BM_FitSegment(benchmark::State& state) {
  const auto& in = input();
  const int k = static_cast<int>(state.range(0));
  fit::FitOptions o;
  o.segmentFrames = k;
  for (auto _ : state) {
    NullJobContext job;
    const fit::FitResult r = fit::fitSegment(in, 0, k - 1, o, job);
    benchmark::DoNotOptimize(r.trans.data());
    state.counters["iterations"] = r.iterations;
  }
  state.counters["frames"] = k;
}
BENCHMARK(BM_FitSegment)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond)->Iterations(2);

// k = 100 by pose mode: 0 root only, 1 legs and spine (default), 2 all 23 joints.
void BM_FitSegmentPoseMode(benchmark::State& state) {
  const auto& in = input();
  fit::FitOptions o;
  o.poseMode = static_cast<int>(state.range(0));
  for (auto _ : state) {
    NullJobContext job;
    const fit::FitResult r = fit::fitSegment(in, 0, 99, o, job);
    benchmark::DoNotOptimize(r.trans.data());
    state.counters["iterations"] = r.iterations;
  }
}
BENCHMARK(BM_FitSegmentPoseMode)->Arg(0)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_IcpBaseline(benchmark::State& state) {
  const auto& in = input();
  fit::FitOptions o;
  for (auto _ : state) {
    NullJobContext job;
    const fit::FitResult r = fit::icpBaseline(in, 0, 99, o, job);
    benchmark::DoNotOptimize(r.trans.data());
  }
}
BENCHMARK(BM_IcpBaseline)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
