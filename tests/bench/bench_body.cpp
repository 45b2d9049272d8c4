// Body model figures: full LBS of an SMPL-sized model (V = 6890, F = 13776, random dense
// arrays, 4 skinning influences per vertex like SMPL) over 1000 frames, joints only, model
// loading, the procedural model and visibility sampling.
#include <benchmark/benchmark.h>

#include <random>

#include "core/body/lbs.h"
#include "core/body/procedural_body.h"
#include "core/body/visibility.h"
#include "test_support.h"

using namespace s4d;

namespace {

BodyModel randomSmplSizedModel(int influences) {
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_int_distribution<int> joint(0, 23), vertex(0, 6889);
  BodyModel::Arrays a;
  const int V = 6890, F = 13776;
  a.vTemplate = VertexMatrix::NullaryExpr(V, 3, [&] { return 0.3 * n(rng); });
  a.faces.resize(F, 3);
  for (int f = 0; f < F; ++f) a.faces.row(f) << vertex(rng), vertex(rng), vertex(rng);
  a.jointRegressor = Eigen::MatrixXd::NullaryExpr(24, V, [&] { return std::abs(n(rng)); });
  a.jointRegressor.array().colwise() /= a.jointRegressor.rowwise().sum().array();
  a.weights = Eigen::MatrixXd::Zero(V, 24);
  for (int v = 0; v < V; ++v)
    for (int k = 0; k < influences; ++k) a.weights(v, influences == 24 ? k : joint(rng)) += 1.0 + k;
  a.weights.array().colwise() /= a.weights.rowwise().sum().array();
  a.shapedirs = Eigen::MatrixXd::NullaryExpr(3 * V, 10, [&] { return 0.01 * n(rng); });
  a.posedirs = Eigen::MatrixXd::NullaryExpr(3 * V, 207, [&] { return 0.01 * n(rng); });
  a.parents = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21};
  return BodyModel(std::move(a), "<bench>");
}

const BodyModel& smplSized() {
  static const BodyModel m = randomSmplSizedModel(4);
  return m;
}

SmplMotion randomMotion(int frames) {
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0.0, 0.4);
  SmplMotion m;
  for (int i = 0; i < frames; ++i) {
    SmplPose p;
    for (double& v : p) v = n(rng);
    m.poses.push_back(p);
    m.trans.emplace_back(n(rng), n(rng), n(rng));
  }
  return m;
}

void BM_Lbs1000Frames(benchmark::State& state) {
  const BodyModel& m =
      state.range(1) == 24 ? *new BodyModel(randomSmplSizedModel(24)) : smplSized();
  const SmplMotion motion = randomMotion(1000);
  for (auto _ : state) {
    const MotionMeshes out =
        evaluateMotion(m, motion, {.withVertices = true, .threads = int(state.range(0))});
    benchmark::DoNotOptimize(out.vertices.back().data());
  }
  state.counters["frames/s"] =
      benchmark::Counter(1000.0 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Lbs1000Frames)
    ->Args({1, 4})
    ->Args({2, 4})
    ->Args({1, 24})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);

// The same work streamed through one reused buffer: the compute without 165 MB of output.
void BM_LbsStreamed1000Frames(benchmark::State& state) {
  const SmplMotion motion = randomMotion(1000);
  for (auto _ : state) {
    double sum = 0;
    forEachBodyFrame(
        smplSized(), motion, {.threads = int(state.range(0))},
        [&](std::size_t, const JointMatrix&, const VertexMatrix& v) { sum += v(0, 0); });
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_LbsStreamed1000Frames)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

void BM_Joints1000Frames(benchmark::State& state) {
  const SmplMotion motion = randomMotion(1000);
  for (auto _ : state) {
    const MotionMeshes out = evaluateMotion(smplSized(), motion, {.withVertices = false});
    benchmark::DoNotOptimize(out.joints.back().data());
  }
}
BENCHMARK(BM_Joints1000Frames)->Unit(benchmark::kMillisecond);

void BM_LoadSmplSizedNpz(benchmark::State& state) {
  static test::TempDir dir("bench-body");
  const auto path = dir / (state.range(0) ? "deflated.npz" : "stored.npz");
  smplSized().save(path, state.range(0) != 0);
  for (auto _ : state) benchmark::DoNotOptimize(BodyModel::load(path).vertexCount());
  state.counters["MB"] = double(std::filesystem::file_size(path)) / 1e6;
}
BENCHMARK(BM_LoadSmplSizedNpz)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_SaveSmplSizedNpz(benchmark::State& state) {
  static test::TempDir dir("bench-body");
  for (auto _ : state) smplSized().save(dir / "out.npz", state.range(0) != 0);
}
BENCHMARK(BM_SaveSmplSizedNpz)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_ProceduralModel(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(makeProceduralBodyModel().vertexCount());
}
BENCHMARK(BM_ProceduralModel)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_SampleVisibleSurface(benchmark::State& state) {
  static const BodyModel m = makeProceduralBodyModel();
  std::size_t n = 0;
  for (auto _ : state) {
    n = sampleVisibleSurface(m.vTemplate(), m.faces(), Eigen::Vector3d(1, 0.3, 6)).size();
    benchmark::DoNotOptimize(n);
  }
  state.counters["points"] = double(n);
}
BENCHMARK(BM_SampleVisibleSurface)->Unit(benchmark::kMillisecond);

}  // namespace
