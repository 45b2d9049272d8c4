// Scene map levels of detail: voxel grid against closed-form and numpy answers, streaming
// reads, the on-disk cache (reuse, invalidation, corruption), progress and cancel.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "core/pointcloud/pcd.h"
#include "core/pointcloud/ply.h"
#include "core/pointcloud/point_stream.h"
#include "core/pointcloud/scene_lod.h"
#include "core/pointcloud/voxel_accumulator.h"
#include "pointcloud_test_util.h"
#include "test_support.h"

namespace s4d {
namespace {
namespace fs = std::filesystem;

TEST(VoxelAccumulator, RegularGridGivesVoxelCentres) {
  // Points at 0.05 + 0.1 k in a 1 m cube; 0.2 m voxels hold 2 x 2 x 2 of them.
  PointCloud grid;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k) {
        grid.xyz.emplace_back(0.05f + 0.1f * i, 0.05f + 0.1f * j, 0.05f + 0.1f * k);
        grid.intensity.push_back(float(i));
        grid.rgb.push_back(std::uint32_t(10 * k) << 8);
      }
  VoxelAccumulator acc(0.2f, Eigen::Vector3d::Zero(), true, true);
  acc.add(grid);
  EXPECT_EQ(acc.voxelCount(), 125u);
  EXPECT_EQ(acc.pointCount(), 1000u);
  const PointCloud c = acc.centroids();
  ASSERT_EQ(c.size(), 125u);
  for (std::size_t v = 0; v < c.size(); ++v) {
    for (int a = 0; a < 3; ++a) {
      const float rel = c.xyz[v][a] / 0.2f - 0.5f;  // centre of voxel n is 0.2 (n + 0.5)
      EXPECT_NEAR(rel, std::round(rel), 1e-4) << v;
    }
    // Intensity = mean of i over two neighbouring columns = 2n + 0.5.
    const float n = std::floor(c.xyz[v].x() / 0.2f);
    EXPECT_FLOAT_EQ(c.intensity[v], 2 * n + 0.5f);
    const float kz = std::floor(c.xyz[v].z() / 0.2f);
    EXPECT_EQ(c.rgb[v], std::uint32_t(std::lround(10 * (2 * kz + 0.5)) << 8));
  }
  EXPECT_EQ(acc.centroids(50).size(), 50u);  // cap: an even subsample
}

TEST(VoxelAccumulator, CoarseLevelFromFineEqualsDirectVoxelization) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-20.f, 20.f);
  PointCloud cloud;
  for (int i = 0; i < 200000; ++i) cloud.xyz.emplace_back(u(rng), u(rng), 0.1f * u(rng));
  const Eigen::Vector3d origin = cloud.xyz[0].cast<double>();
  VoxelAccumulator fine(0.1f, origin, false, false), direct(0.4f, origin, false, false);
  fine.add(cloud);
  direct.add(cloud);
  VoxelAccumulator merged(0.4f, origin, false, false);
  merged.addFiner(fine);
  EXPECT_EQ(merged.voxelCount(), direct.voxelCount());
  EXPECT_EQ(merged.pointCount(), direct.pointCount());
  auto sorted = [](PointCloud c) {
    std::sort(c.xyz.begin(), c.xyz.end(), [](const auto& a, const auto& b) {
      return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
    });
    return c;
  };
  const PointCloud a = sorted(merged.centroids()), b = sorted(direct.centroids());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_LT((a.xyz[i] - b.xyz[i]).norm(), 1e-4f) << i;
}

TEST(VoxelAccumulator, FarFromOriginKeepsPrecisionAndCountsOutOfRange) {
  PointCloud c;
  c.xyz = {{500000.01f, 4000000.f, 10.f}, {500000.03f, 4000000.f, 10.f}};
  VoxelAccumulator acc(0.5f, c.xyz[0].cast<double>(), false, false);
  acc.add(c);
  const PointCloud out = acc.centroids();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out.xyz[0].x(), 0.5 * (double(c.xyz[0].x()) + c.xyz[1].x()), 0.07);
  PointCloud far;
  far.xyz = {{5e6f, 0, 0}};  // 10^7 voxels away: beyond the key range
  acc.add(far);
  EXPECT_EQ(acc.outOfRange(), 1u);
}

TEST(PointStream, ChunksEqualWholeFileReads) {
  const fs::path ply = test::lidarData("scan_pair_small_gicp_ply/source.ply");
  const fs::path bin = test::lidarData("map/hdl_localization_map2.pcd");
  const fs::path cmp = test::lidarData("pcl_testdata/milk.pcd");
  for (const fs::path& file : {ply, bin, cmp}) {
    SCOPED_TRACE(file.string());
    PointStream stream(file);
    EXPECT_EQ(stream.streamsFromDisk(), file != cmp);
    const PointCloud whole = file.extension() == ".ply" ? readPlyCloud(file) : readPcd(file).cloud;
    PointCloud all, chunk;
    while (stream.next(chunk, 7777)) {
      EXPECT_LE(chunk.size(), 7777u);
      all.xyz.insert(all.xyz.end(), chunk.xyz.begin(), chunk.xyz.end());
      all.intensity.insert(all.intensity.end(), chunk.intensity.begin(), chunk.intensity.end());
    }
    EXPECT_EQ(stream.pointsRead(), stream.totalPoints());
    test::expectCloudsEqual(whole, all);
  }
  test::TempDir dir("stream");
  const std::string full = test::readBytes(bin);
  test::writeBytes(dir / "t.pcd", full.substr(0, full.size() - 1));
  test::expectFormatError([&] { PointStream s(dir / "t.pcd"); }, dir / "t.pcd", "truncated");
  test::writeBytes(dir / "x.xyz", "1 2 3\n");
  test::expectFormatError([&] { PointStream s(dir / "x.xyz"); }, dir / "x.xyz", "extension");
}

class RecordingJob : public JobContext {
 public:
  void reportProgress(double f, std::string_view) override { fractions.push_back(f); }
  bool isCancelled() const override {
    return cancelAfter >= 0 && int(fractions.size()) > cancelAfter;
  }
  std::vector<double> fractions;
  int cancelAfter = -1;
};

TEST(SceneLod, RealMapLevelsMatchNumpyVoxelCounts) {
  const fs::path map = test::lidarData("map/hdl_localization_map2.pcd");
  SceneLodOptions options;
  options.chunkPoints = 10000;  // many chunks
  options.useCache = false;
  RecordingJob job;
  const SceneLod lod = buildSceneLod(map, options, job);
  ASSERT_EQ(lod.levels.size(), 4u);
  EXPECT_EQ(lod.sourcePoints, 101080u);
  EXPECT_EQ(lod.droppedPoints, 0u);
  ASSERT_FALSE(job.fractions.empty());
  EXPECT_TRUE(std::is_sorted(job.fractions.begin(), job.fractions.end()));
  EXPECT_DOUBLE_EQ(job.fractions.back(), 1.0);

  const auto r = test::runPython(R"(
import numpy as np
raw = open(')" + map.string() + R"(', 'rb').read()
off = raw.index(b'DATA binary\n') + 12
p = np.frombuffer(raw, dtype='<f4', count=101080 * 4, offset=off).reshape(-1, 4)[:, :3].astype(np.float64)
rel = p - p[0]
for s in (0.05, 0.1, 0.2, 0.4):
    inv = 1.0 / float(np.float32(s))
    keys = np.floor(rel * inv).astype(np.int64)
    _, idx, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    means = np.zeros((len(counts), 3))
    np.add.at(means, idx.ravel(), p)
    means /= counts[:, None]
    print(len(counts), repr(means[:, 0].mean()), repr(means[:, 2].mean()))
)");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  std::istringstream s(r.output);
  for (const auto& level : lod.levels) {
    SCOPED_TRACE(level.voxelSize);
    std::size_t count;
    double mx, mz;
    s >> count >> mx >> mz;
    EXPECT_EQ(level.voxelCount, count);
    ASSERT_EQ(level.cloud.size(), count);
    double sx = 0, sz = 0;
    for (const auto& p : level.cloud.xyz) sx += p.x(), sz += p.z();
    EXPECT_NEAR(sx / double(count), mx, 1e-3);
    EXPECT_NEAR(sz / double(count), mz, 1e-3);
    EXPECT_TRUE(level.cloud.hasIntensity());
  }
  EXPECT_GT(lod.levels[0].cloud.size(), lod.levels[3].cloud.size());
}

TEST(SceneLod, CapLimitsPointsPerLevel) {
  SceneLodOptions options;
  options.useCache = false;
  options.maxPointsPerLevel = 1000;
  NullJobContext job;
  const SceneLod lod =
      buildSceneLod(test::lidarData("scan_pair_small_gicp_ply/target.ply"), options, job);
  for (const auto& l : lod.levels) {
    EXPECT_LE(l.cloud.size(), 1000u);
    if (l.voxelCount >= 1000) EXPECT_EQ(l.cloud.size(), 1000u);
  }
}

TEST(SceneLod, CacheIsReusedAndRebuiltWhenSourceOrOptionsChange) {
  test::TempDir dir("lod");
  const fs::path map = dir / "map.pcd";
  fs::copy_file(test::lidarData("map/hdl_localization_map2.pcd"), map);
  SceneLodOptions options;
  options.cacheDir = dir / "cache";
  NullJobContext job;
  const SceneLod built = openSceneLod(map, options, job);
  EXPECT_FALSE(built.fromCache);
  ASSERT_TRUE(fs::exists(sceneLodCachePath(map, options)));
  EXPECT_EQ(built.cachePath, sceneLodCachePath(map, options));

  const SceneLod cached = openSceneLod(map, options, job);
  EXPECT_TRUE(cached.fromCache);
  ASSERT_EQ(cached.levels.size(), built.levels.size());
  for (std::size_t i = 0; i < built.levels.size(); ++i) {
    EXPECT_EQ(cached.levels[i].voxelCount, built.levels[i].voxelCount);
    test::expectCloudsEqual(built.levels[i].cloud, cached.levels[i].cloud);
  }
  EXPECT_EQ(cached.sourcePoints, built.sourcePoints);

  SceneLodOptions other = options;
  other.voxelSizes = {0.1f, 0.3f};
  EXPECT_FALSE(openSceneLod(map, other, job).fromCache);
  EXPECT_TRUE(openSceneLod(map, other, job).fromCache);

  // A changed source (new mtime and size) invalidates the cache.
  PointCloud small;
  small.xyz = {{0, 0, 0}, {1.02f, 1.02f, 1.02f}, {1.03f, 1.03f, 1.03f}};  // 2 voxels
  writePcd(map, small);
  fs::last_write_time(map, fs::last_write_time(map) + std::chrono::seconds(5));
  const SceneLod rebuilt = openSceneLod(map, options, job);
  EXPECT_FALSE(rebuilt.fromCache);
  EXPECT_EQ(rebuilt.levels[0].cloud.size(), 2u);

  // A truncated or garbage cache file is rebuilt, never a crash.
  const fs::path cache = sceneLodCachePath(map, options);
  const std::string bytes = test::readBytes(cache);
  test::writeBytes(cache, bytes.substr(0, bytes.size() / 2));
  EXPECT_FALSE(openSceneLod(map, options, job).fromCache);
  test::writeBytes(cache, std::string(100, 'x'));
  EXPECT_FALSE(openSceneLod(map, options, job).fromCache);
  EXPECT_TRUE(openSceneLod(map, options, job).fromCache);
}

TEST(SceneLod, CancelStopsTheBuild) {
  SceneLodOptions options;
  options.chunkPoints = 5000;
  options.useCache = false;
  RecordingJob job;
  job.cancelAfter = 3;
  EXPECT_THROW(buildSceneLod(test::lidarData("map/hdl_localization_map2.pcd"), options, job),
               Cancelled);
  EXPECT_LT(job.fractions.back(), 0.5);
}

TEST(SceneLod, BadOptionsAndBadSources) {
  test::TempDir dir("lod");
  NullJobContext job;
  const fs::path map = test::lidarData("map/hdl_localization_map2.pcd");
  SceneLodOptions o;
  o.voxelSizes = {0.2f, 0.1f};
  EXPECT_THROW(buildSceneLod(map, o, job), InvalidArgument);
  o.voxelSizes = {};
  EXPECT_THROW(buildSceneLod(map, o, job), InvalidArgument);
  o.voxelSizes = {-1.f};
  EXPECT_THROW(buildSceneLod(map, o, job), InvalidArgument);
  SceneLodOptions ok;
  ok.cacheDir = dir / "c";
  test::writeBytes(dir / "bad.ply",
                   "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n");
  test::expectFormatError([&] { openSceneLod(dir / "bad.ply", ok, job); }, dir / "bad.ply",
                          "no x, y and z");
  EXPECT_THROW(openSceneLod(dir / "missing.pcd", ok, job), FormatError);
}

}  // namespace
}  // namespace s4d
