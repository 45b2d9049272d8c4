// PCD loading on a 131,072-point Ouster-size frame (128 rings x 1024 columns; fields
// x y z intensity ring timestamp): our reader for DATA binary and binary_compressed, side by
// side with a plain read of the same file (the floor) and PCL's pcl::io::loadPCDFile into
// pcl::PointCloud<pcl::PointXYZI>. Also: listing a 20,000-frame LiDAR folder.
#include <benchmark/benchmark.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <fstream>
#include <random>

#include "core/pointcloud/file_buffer.h"
#include "core/pointcloud/lidar_frame_folder.h"
#include "core/pointcloud/pcd.h"

namespace {
namespace fs = std::filesystem;

const fs::path& benchDir() {
  static const fs::path dir = [] {
    fs::path d = fs::path(S4D_BINARY_DIR) / "bench-tmp" / "pcd";
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

// A spinning-LiDAR sweep: smooth ranges with noise, as real frames compress.
s4d::PointCloud ousterFrame() {
  s4d::PointCloud c;
  std::mt19937 rng(42);
  std::normal_distribution<float> noise(0.f, 0.02f);
  const int rings = 128, cols = 1024;
  for (int col = 0; col < cols; ++col) {
    const float az = 2.f * float(M_PI) * float(col) / float(cols);
    for (int ring = 0; ring < rings; ++ring) {
      const float el = (-22.5f + 45.f * float(ring) / float(rings - 1)) * float(M_PI) / 180.f;
      const float r = 8.f + 4.f * std::sin(3.f * az) + 2.f * std::cos(5.f * el) + noise(rng);
      c.xyz.emplace_back(r * std::cos(el) * std::cos(az), r * std::cos(el) * std::sin(az),
                         r * std::sin(el));
      c.intensity.push_back(float(int(50 + 40 * std::sin(az * 7.f) + 10 * noise(rng))));
      c.ring.push_back(static_cast<std::uint16_t>(ring));
      c.time.push_back(1634710215.0 + 0.1 * double(col) / cols);
    }
  }
  return c;
}

const fs::path& frameFile(s4d::PcdEncoding e) {
  static std::map<s4d::PcdEncoding, fs::path> files;
  auto& f = files[e];
  if (f.empty()) {
    f = benchDir() / (std::string("ouster_") + s4d::pcdEncodingName(e) + ".pcd");
    const s4d::PointCloud cloud = ousterFrame();
    s4d::writePcd(f, cloud, {.encoding = e});
    // Refuse to time a broken reader: PCL must read what we wrote, with the same points.
    pcl::PointCloud<pcl::PointXYZI> pc;
    if (pcl::io::loadPCDFile(f.string(), pc) != 0 || pc.size() != cloud.size() ||
        pc[777].x != cloud.xyz[777].x() || pc[777].intensity != cloud.intensity[777])
      throw std::runtime_error("PCL disagrees with our file " + f.string());
  }
  return f;
}

void BM_PlainRead(benchmark::State& state) {
  const fs::path& f = frameFile(static_cast<s4d::PcdEncoding>(state.range(0)));
  for (auto _ : state) {
    auto buf = s4d::readFileBuffer(f);
    benchmark::DoNotOptimize(buf.data.get());
  }
  state.SetLabel(std::to_string(fs::file_size(f)) + " bytes");
}

void BM_S4dReadPcd(benchmark::State& state) {
  const fs::path& f = frameFile(static_cast<s4d::PcdEncoding>(state.range(0)));
  std::size_t n = 0;
  for (auto _ : state) {
    const auto r = s4d::readPcd(f);
    n = r.cloud.size();
    benchmark::DoNotOptimize(r.cloud.xyz.data());
  }
  state.SetItemsProcessed(std::int64_t(state.iterations() * n));
}

void BM_PclLoadPcdFile(benchmark::State& state) {
  const fs::path& f = frameFile(static_cast<s4d::PcdEncoding>(state.range(0)));
  for (auto _ : state) {
    pcl::PointCloud<pcl::PointXYZI> cloud;
    pcl::io::loadPCDFile(f.string(), cloud);
    benchmark::DoNotOptimize(cloud.points.data());
  }
}

void BM_S4dWritePcd(benchmark::State& state) {
  const auto e = static_cast<s4d::PcdEncoding>(state.range(0));
  const s4d::PointCloud cloud = ousterFrame();
  for (auto _ : state) {
    std::string bytes = s4d::encodePcd(cloud, {.encoding = e});
    benchmark::DoNotOptimize(bytes.data());
  }
}

void BM_ListFrameFolder20k(benchmark::State& state) {
  const fs::path dir = benchDir() / "frames20k";
  if (!fs::exists(dir / s4d::frameFileName(1634710000.0 + 0.05 * 19999))) {
    fs::create_directories(dir);
    for (int i = 0; i < 20000; ++i)
      std::ofstream(dir / s4d::frameFileName(1634710000.0 + 0.05 * i));
  }
  for (auto _ : state) {
    s4d::LidarFrameFolder folder(dir);
    benchmark::DoNotOptimize(folder.size());
  }
}

constexpr int kBinary = int(s4d::PcdEncoding::Binary);
constexpr int kCompressed = int(s4d::PcdEncoding::BinaryCompressed);
BENCHMARK(BM_PlainRead)->Arg(kBinary)->Arg(kCompressed)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_S4dReadPcd)->Arg(kBinary)->Arg(kCompressed)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PclLoadPcdFile)->Arg(kBinary)->Arg(kCompressed)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_S4dWritePcd)->Arg(kBinary)->Arg(kCompressed)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ListFrameFolder20k)->Unit(benchmark::kMillisecond);

}  // namespace
