// Tracker and MOT-metric throughput on a crowded scene: 20 people walking at random
// velocities in a 1920x1080 frame, box jitter, 5 % missed detections, one false positive
// per frame; 3,000 frames (100 s at 30 fps), 60k detections. Budget: > 2,000 frames/s.

#include <benchmark/benchmark.h>

#include <random>

#include "core/eval/mot_metrics.h"
#include "core/track/join_hints.h"
#include "core/track/tracker.h"

namespace {

using namespace s4d;

struct Scene {
  std::vector<Detection> truth;       // trackId = person
  std::vector<Detection> detections;  // what the detector reports (no IDs)
  int frames = 0;
};

Scene crowd(int frames, int people, bool keypoints) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> n(0, 1);
  struct Walker {
    double x, y, vx, vy, h;
  };
  std::vector<Walker> w(people);
  for (auto& p : w) {
    p = {100 + 1700 * u(rng), 300 + 600 * u(rng), 6 * (u(rng) - 0.5), 2 * (u(rng) - 0.5),
         120 + 200 * u(rng)};
  }
  Scene s;
  s.frames = frames;
  for (int f = 0; f < frames; ++f) {
    for (int i = 0; i < people; ++i) {
      Walker& p = w[i];
      p.x += p.vx;
      p.y += p.vy;
      if (p.x < 50 || p.x > 1870) p.vx = -p.vx;
      if (p.y < 200 || p.y > 1000) p.vy = -p.vy;
      Detection d;
      d.frame = f;
      d.trackId = i;
      d.box = {p.x - 0.2 * p.h, p.y - 0.5 * p.h, p.x + 0.2 * p.h, p.y + 0.5 * p.h};
      s.truth.push_back(d);
      if (u(rng) < 0.05) continue;
      Detection m = d;
      m.trackId = -1;
      const double j = 0.02 * p.h;
      m.box = {d.box.x1 + j * n(rng), d.box.y1 + j * n(rng), d.box.x2 + j * n(rng),
               d.box.y2 + j * n(rng)};
      if (keypoints) {
        m.hasKeypoints = true;
        for (int k = 0; k < kCocoJointCount; ++k) {
          m.keypoints[k] = {p.x + 0.15 * p.h * std::sin(k), p.y + p.h * (k / 17.0 - 0.5), 0.9};
        }
      }
      s.detections.push_back(m);
    }
    Detection fp;
    fp.frame = f;
    const double x = 1900 * u(rng), y = 1000 * u(rng);
    fp.box = {x, y, x + 40, y + 100};
    s.detections.push_back(fp);
  }
  return s;
}

void BM_TrackBoxes(benchmark::State& state) {
  const Scene s = crowd(3000, 20, false);
  track::TrackerOptions o;
  o.keypointWeight = 0;
  for (auto _ : state) {
    auto r = track::trackDetections(s.detections, o);
    benchmark::DoNotOptimize(r.detections.data());
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * s.frames);  // frames
}
BENCHMARK(BM_TrackBoxes)->Unit(benchmark::kMillisecond);

void BM_TrackBoxesAndKeypoints(benchmark::State& state) {
  const Scene s = crowd(3000, 20, true);
  for (auto _ : state) {
    auto r = track::trackDetections(s.detections);
    benchmark::DoNotOptimize(r.detections.data());
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * s.frames);
}
BENCHMARK(BM_TrackBoxesAndKeypoints)->Unit(benchmark::kMillisecond);

void BM_MotEvaluate(benchmark::State& state) {
  const Scene s = crowd(3000, 20, false);
  std::vector<Detection> tracked;
  for (const Detection& d : track::trackDetections(s.detections).detections) {
    if (d.trackId >= 0) tracked.push_back(d);
  }
  eval::MotMetrics m;
  for (auto _ : state) {
    m = eval::evaluateMot(s.truth, tracked);
    benchmark::DoNotOptimize(m.mota);
  }
  state.counters["FN"] = m.misses;
  state.counters["FP"] = m.falsePositives;
  state.counters["IDF1"] = m.idf1;
  state.counters["IDsw"] = m.switches;
  state.SetItemsProcessed(std::int64_t(state.iterations()) * s.frames);
}
BENCHMARK(BM_MotEvaluate)->Unit(benchmark::kMillisecond);

void BM_JoinHints(benchmark::State& state) {
  const Scene s = crowd(3000, 20, false);
  const auto tracked = track::trackDetections(s.detections).detections;
  std::size_t n = 0;
  for (auto _ : state) {
    n = track::suggestJoins(tracked).size();
    benchmark::DoNotOptimize(n);
  }
  state.counters["hints"] = double(n);
}
BENCHMARK(BM_JoinHints)->Unit(benchmark::kMillisecond);

}  // namespace
