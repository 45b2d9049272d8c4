// Scene map throughput at the real sensor's resolution (128 x 1024 returns per frame), mesh
// fusion, and registration time on the real outdoor scan pair.

#include <benchmark/benchmark.h>

#include <memory>

#include "core/base/job.h"
#include "core/mapping/map_input.h"
#include "core/mapping/registration.h"
#include "core/mapping/scene_map.h"
#include "core/mapping/scene_mesh.h"
#include "core/mapping/trajectory_check.h"
#include "core/synth/generator.h"
#include "test_support.h"

namespace {

using namespace s4d;

// A 5 s capture with the full-resolution LiDAR (100 frames); video kept tiny.
const std::filesystem::path& fullResolutionSequence() {
  static std::unique_ptr<test::TempDir> dir;
  if (!dir) {
    dir = std::make_unique<test::TempDir>("benchmap");
    synth::SynthOptions o = synth::lightSynthOptions(5);
    o.lidarBeams = 128;
    o.lidarColumns = 1024;
    NullJobContext job;
    synth::generateCapture(o, dir->path(), job);
  }
  return dir->path();
}

constexpr int kFrameStride = 5;  // 20 of the 100 frames: keeps the run short

void BM_SceneMapBuild(benchmark::State& state) {
  const mapping::MapInput input = mapping::openSequenceMapInput(fullResolutionSequence());
  mapping::SceneMapOptions o;
  o.voxelSize = 0.05;
  o.frameStride = kFrameStride;
  o.carve = state.range(0) != 0;
  NullJobContext job;
  mapping::SceneMapStats stats;
  for (auto _ : state) {
    stats = mapping::buildSceneMap(input, o, job).stats;
    benchmark::DoNotOptimize(stats.mapPoints);
  }
  state.counters["frames/s"] =
      benchmark::Counter(double(stats.framesUsed), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["points"] = double(stats.mapPoints);
  state.counters["carved"] = double(stats.carvedVoxels);
  state.counters["bytes/voxel"] = stats.bytesPerVoxel;
}
BENCHMARK(BM_SceneMapBuild)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_SceneMesh(benchmark::State& state) {
  const mapping::MapInput input = mapping::openSequenceMapInput(fullResolutionSequence());
  mapping::SceneMapOptions o;
  o.frameStride = kFrameStride;
  NullJobContext job;
  std::unique_ptr<mapping::SceneMapBuilder> builder;
  mapping::buildSceneMap(input, o, job, &builder);
  mapping::SceneMeshOptions m;
  m.tsdf.voxelSize = 0.05;
  m.frameStride = kFrameStride;
  mapping::SceneMeshStats stats;
  for (auto _ : state)
    benchmark::DoNotOptimize(mapping::buildSceneMesh(input, *builder, m, job, &stats));
  state.counters["frames/s"] =
      benchmark::Counter(double(stats.framesFused), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["faces"] = double(stats.faces);
}
BENCHMARK(BM_SceneMesh)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_Register(benchmark::State& state) {
  const auto dir = test::sharedTestData() / "lidar" / "scan_pair_fast_gicp";
  const PointCloud source = mapping::readCloudFile(dir / "251371071.pcd");
  const PointCloud target = mapping::readCloudFile(dir / "251370668.pcd");
  mapping::RegistrationOptions o;
  o.method = static_cast<mapping::RegistrationMethod>(state.range(0));
  o.voxelSize = 0.25;
  mapping::RegistrationResult r;
  for (auto _ : state) r = mapping::registerClouds(source, target, o);
  state.SetLabel(mapping::registrationMethodName(o.method));
  state.counters["fitness"] = r.fitness;
  state.counters["rmse"] = r.inlierRmse;
}
BENCHMARK(BM_Register)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_TrajectoryCheck(benchmark::State& state) {
  const mapping::MapInput input = mapping::openSequenceMapInput(fullResolutionSequence());
  mapping::TrajectoryCheckOptions o;
  o.stride = kFrameStride;
  NullJobContext job;
  std::size_t frames = 0;
  for (auto _ : state) frames = mapping::checkTrajectory(input, o, job).frames.size();
  state.counters["frames/s"] =
      benchmark::Counter(double(frames), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_TrajectoryCheck)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
