// Throughput of the text/JSON readers and writers of core/formats on realistic sizes:
// the real CMU BVH (2 MB, 2752 frames x 96 channels), a 20-minute SLOPER4D trajectory at
// 20 Hz, 100k MOT boxes and 10k COCO keypoint results.

#include <benchmark/benchmark.h>

#include <random>

#include "core/base/file_util.h"
#include "core/formats/bvh.h"
#include "core/formats/coco_json.h"
#include "core/formats/mot_text.h"
#include "core/formats/trajectory_io.h"
#include "test_support.h"

namespace {

using namespace s4d;

const std::filesystem::path kCmu = test::sharedTestData() / "bvh/cmu_01_01.bvh";

void BM_BvhParseCmu(benchmark::State& state) {
  const std::string text = readFileText(kCmu);
  for (auto _ : state) {
    BvhMotion m = parseBvh(text, kCmu.string());
    benchmark::DoNotOptimize(m.values.data());
  }
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(text.size()));
}
BENCHMARK(BM_BvhParseCmu)->Unit(benchmark::kMillisecond);

void BM_BvhForwardKinematicsAllFrames(benchmark::State& state) {
  const BvhMotion m = readBvh(kCmu);
  BvhPose pose;
  for (auto _ : state) {
    for (int f = 0; f < m.frameCount; ++f) computeBvhPose(m, f, pose);
    benchmark::DoNotOptimize(pose.positions.data());
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * m.frameCount);  // frames
}
BENCHMARK(BM_BvhForwardKinematicsAllFrames)->Unit(benchmark::kMillisecond);

void BM_BvhFormatCmu(benchmark::State& state) {
  const BvhMotion m = readBvh(kCmu);
  for (auto _ : state) {
    std::string text = formatBvh(m);
    benchmark::DoNotOptimize(text.data());
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * m.frameCount);
}
BENCHMARK(BM_BvhFormatCmu)->Unit(benchmark::kMillisecond);

Trajectory makeTrajectory(int n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  Trajectory t(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    t[std::size_t(i)].frameId = i;
    t[std::size_t(i)].time = 1634710215.0 + 0.05 * i;
    t[std::size_t(i)].translation = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 50;
    t[std::size_t(i)].rotation = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
  }
  return t;
}

void BM_SloperTrajectoryReadWrite(benchmark::State& state) {
  test::TempDir dir("bench");
  const auto file = dir / "lidar_trajectory.txt";
  const Trajectory t = makeTrajectory(24000);  // 20 min at 20 Hz
  for (auto _ : state) {
    writeSloperTrajectory(file, t);
    Trajectory back = readSloperTrajectory(file);
    benchmark::DoNotOptimize(back.data());
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(t.size()));
}
BENCHMARK(BM_SloperTrajectoryReadWrite)->Unit(benchmark::kMillisecond);

std::vector<Detection> makeBoxes(std::size_t n) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0, 1000);
  std::vector<Detection> dets(n);
  for (std::size_t i = 0; i < dets.size(); ++i) {
    dets[i].frame = int(i / 10);
    dets[i].trackId = int(i % 10);
    const double x = u(rng), y = u(rng);
    dets[i].box = {x, y, x + u(rng) / 10, y + u(rng) / 5};
  }
  return dets;
}

void BM_MotWrite(benchmark::State& state) {
  test::TempDir dir("bench");
  const auto dets = makeBoxes(100000);
  for (auto _ : state) writeMot(dir / "gt.txt", dets);
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(dets.size()));
}
BENCHMARK(BM_MotWrite)->Unit(benchmark::kMillisecond);

void BM_MotRead(benchmark::State& state) {
  test::TempDir dir("bench");
  const auto dets = makeBoxes(100000);
  writeMot(dir / "gt.txt", dets);
  for (auto _ : state) {
    auto back = readMot(dir / "gt.txt");
    benchmark::DoNotOptimize(back.data());
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(dets.size()));
}
BENCHMARK(BM_MotRead)->Unit(benchmark::kMillisecond);

void BM_CocoKeypointResultsReadWrite(benchmark::State& state) {
  test::TempDir dir("bench");
  const auto file = dir / "results.json";
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1000);
  std::vector<CocoResult> results(10000);
  for (std::size_t i = 0; i < results.size(); ++i) {
    results[i].imageId = std::int64_t(i / 2);
    results[i].detection.hasKeypoints = true;
    for (auto& k : results[i].detection.keypoints) k = {u(rng), u(rng), 2};
    results[i].detection.box = {u(rng), u(rng), 1000, 1000};
    results[i].detection.score = u(rng) / 1000;
  }
  for (auto _ : state) {
    writeCocoResults(file, results);
    auto back = readCocoResults(file);
    benchmark::DoNotOptimize(back.data());
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(results.size()));
}
BENCHMARK(BM_CocoKeypointResultsReadWrite)->Unit(benchmark::kMillisecond);

}  // namespace
