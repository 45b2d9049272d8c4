// Scene map levels of detail on a 20M-point binary PCD map (x y z intensity, 320 MB):
// the streaming build (0.05/0.1/0.2/0.4 m, 4M points per level) and the cached reopen.
// Each runs once: the build alone takes seconds.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <random>

#include "core/pointcloud/scene_lod.h"

namespace {
namespace fs = std::filesystem;

constexpr std::size_t kPoints = 20'000'000;

// A 100 m x 100 m scene: gently rolling ground (70%) and building walls 8 m high (30%).
const fs::path& mapFile() {
  static const fs::path file = [] {
    const fs::path dir = fs::path(S4D_BINARY_DIR) / "bench-tmp" / "lod";
    fs::create_directories(dir);
    const fs::path f = dir / "map20m.pcd";
    if (fs::exists(f) && fs::file_size(f) > kPoints * 16) return f;
    std::ofstream out(f, std::ios::binary);
    out << "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
        << "WIDTH " << kPoints << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << kPoints
        << "\nDATA binary\n";
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    std::vector<float> block;
    const std::size_t chunk = 1 << 20;
    for (std::size_t done = 0; done < kPoints; done += chunk) {
      const std::size_t n = std::min(chunk, kPoints - done);
      block.resize(4 * n);
      for (std::size_t i = 0; i < n; ++i) {
        float x, y, z;
        if (u(rng) < 0.7f) {
          x = 100.f * u(rng), y = 100.f * u(rng);
          z = 0.5f * std::sin(0.1f * x) * std::cos(0.07f * y) + 0.01f * u(rng);
        } else {
          const int wall = int(u(rng) * 20.f);  // 20 walls, 10 m long
          const float along = 10.f * u(rng), h = 8.f * u(rng);
          x = 5.f * float(wall % 5) * 4.f + (wall % 2 ? along : 0.f);
          y = 20.f * float(wall / 5) + (wall % 2 ? 0.f : along);
          z = h;
        }
        block[4 * i] = x, block[4 * i + 1] = y, block[4 * i + 2] = z;
        block[4 * i + 3] = float(int(100.f * u(rng)));
      }
      out.write(reinterpret_cast<const char*>(block.data()), std::streamsize(block.size() * 4));
    }
    return f;
  }();
  return file;
}

s4d::SceneLodOptions options() {
  s4d::SceneLodOptions o;
  o.cacheDir = fs::path(S4D_BINARY_DIR) / "bench-tmp" / "lod" / "cache";
  return o;
}

void report(benchmark::State& state, const s4d::SceneLod& lod) {
  for (std::size_t i = 0; i < lod.levels.size(); ++i)
    state.counters["level" + std::to_string(i) + "_points"] = double(lod.levels[i].cloud.size());
  state.counters["level0_voxels"] = double(lod.levels[0].voxelCount);
}

void BM_SceneLodBuild20M(benchmark::State& state) {
  const fs::path& f = mapFile();
  s4d::NullJobContext job;
  for (auto _ : state) {
    const s4d::SceneLod lod = s4d::buildSceneLod(f, options(), job);
    report(state, lod);
  }
}

void BM_SceneLodCachedReopen20M(benchmark::State& state) {
  const fs::path& f = mapFile();
  s4d::NullJobContext job;
  s4d::openSceneLod(f, options(), job);  // make sure the cache exists
  for (auto _ : state) {
    const s4d::SceneLod lod = s4d::openSceneLod(f, options(), job);
    if (!lod.fromCache) state.SkipWithError("cache was not used");
    report(state, lod);
  }
}

BENCHMARK(BM_SceneLodBuild20M)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SceneLodCachedReopen20M)->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace
