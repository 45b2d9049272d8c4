// Human segmentation of one full-resolution (128 x 1024) LiDAR frame of the synthetic scene with
// a box-shaped performer 4 m ahead of the helmet (LiDAR pitched down 30 degrees so that the box
// is seen up to 1.3 m). The budget: well under 50 ms (20 Hz).
#include <array>

#include <benchmark/benchmark.h>

#include "core/points/human_segmentation.h"
#include "core/synth/lidar_sim.h"
#include "core/synth/scene.h"

namespace {

struct Fixture {
  s4d::synth::LidarFrame frame;
  Eigen::Vector3d performer{4.0, 0.5, 0.9};
  Eigen::Vector3d sensor{0.0, 0.0, 1.8};
  Fixture() {
    // A 0.4 x 0.3 x 1.7 m box standing on the ground at (4, 0.5).
    std::vector<Eigen::Vector3f> v;
    for (int k = 0; k < 8; ++k)
      v.emplace_back(4.0f + ((k & 1) ? 0.2f : -0.2f), 0.5f + ((k & 2) ? 0.15f : -0.15f),
                     (k & 4) ? 1.7f : 0.0f);
    const std::vector<std::array<std::uint32_t, 3>> f = {
        {0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
        {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
    const s4d::synth::TriangleBvh body(v, f);
    const s4d::synth::Scene scene = s4d::synth::buildDefaultScene();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = sensor;
    pose.linear() = Eigen::AngleAxisd(30 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
    s4d::synth::Rng rng(1);
    frame = s4d::synth::simulateLidarFrame({}, scene, body, pose, 0.0, 0.05, rng);
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void BM_SegmentHumanFullFrame(benchmark::State& state) {
  const Fixture& fx = fixture();
  std::size_t tp = 0, found = 0;
  for (auto _ : state) {
    const s4d::points::HumanSegment h =
        s4d::points::segmentHuman(fx.frame.cloud, fx.performer, {}, fx.sensor);
    benchmark::DoNotOptimize(h.indices.data());
    found = h.indices.size();
    tp = 0;
    for (const auto i : h.indices)
      tp += std::binary_search(fx.frame.humanIndices.begin(), fx.frame.humanIndices.end(), i);
  }
  state.counters["frame_points"] = double(fx.frame.cloud.size());
  state.counters["true_points"] = double(fx.frame.humanIndices.size());
  state.counters["precision"] = found ? double(tp) / found : 0.0;
  state.counters["recall"] =
      fx.frame.humanIndices.empty() ? 0.0 : double(tp) / fx.frame.humanIndices.size();
  state.counters["frames_per_s"] =
      benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SegmentHumanFullFrame)->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace
