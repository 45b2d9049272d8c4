#include "core/pointcloud/scene_lod.h"

#include <cmath>
#include <cstdlib>
#include <memory>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/base/log.h"
#include "core/pointcloud/point_stream.h"
#include "core/pointcloud/scene_lod_cache.h"
#include "core/pointcloud/voxel_accumulator.h"

namespace s4d {
namespace {

void checkOptions(const SceneLodOptions& o) {
  if (o.voxelSizes.empty()) throw InvalidArgument("scene LOD: no voxel sizes given");
  for (std::size_t i = 0; i < o.voxelSizes.size(); ++i) {
    const float s = o.voxelSizes[i];
    if (!(s > 0) || !std::isfinite(s))
      throw InvalidArgument("scene LOD: voxel size " + std::to_string(s) + " is not positive");
    if (i > 0 && !(s > o.voxelSizes[i - 1]))
      throw InvalidArgument("scene LOD: voxel sizes must be strictly ascending");
  }
  if (o.chunkPoints == 0) throw InvalidArgument("scene LOD: chunkPoints must be positive");
  if (o.maxPointsPerLevel == 0)
    throw InvalidArgument("scene LOD: maxPointsPerLevel must be positive");
}

std::filesystem::path defaultCacheDir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return std::filesystem::path(xdg) / "sloper4d-studio" / "lod";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache" / "sloper4d-studio" / "lod";
  return std::filesystem::temp_directory_path() / "sloper4d-studio-lod";
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace

std::filesystem::path sceneLodCachePath(const std::filesystem::path& source,
                                        const SceneLodOptions& options) {
  std::error_code ec;
  const std::string abs = std::filesystem::absolute(source, ec).lexically_normal().string();
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(fnv1a(abs)));
  const std::filesystem::path dir = options.cacheDir.empty() ? defaultCacheDir() : options.cacheDir;
  return dir / (source.stem().string() + "-" + hex + ".s4dlod");
}

SceneLod buildSceneLod(const std::filesystem::path& source, const SceneLodOptions& options,
                       JobContext& job) {
  checkOptions(options);
  PointStream stream(source);
  SceneLod lod;
  lod.source = source;
  lod.sourcePoints = stream.totalPoints();
  const bool withIntensity = stream.hasIntensity();
  const bool withRgb = stream.hasRgb();

  // Only the finest level sees every point; coarser ones are merged from it afterwards.
  std::unique_ptr<VoxelAccumulator> finest;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // the first point: keys stay small
  PointCloud chunk;
  job.reportProgress(0, "reading scene map");
  while (stream.next(chunk, options.chunkPoints)) {
    job.throwIfCancelled();
    if (!finest && !chunk.empty()) {
      origin = chunk.xyz[0].cast<double>();
      finest =
          std::make_unique<VoxelAccumulator>(options.voxelSizes[0], origin, withIntensity, withRgb);
    }
    if (finest) finest->add(chunk);
    const double done =
        lod.sourcePoints ? double(stream.pointsRead()) / double(lod.sourcePoints) : 1;
    job.reportProgress(0.9 * done, "voxelizing scene map");
  }
  lod.droppedPoints = stream.droppedNaN();
  if (!finest)
    finest =
        std::make_unique<VoxelAccumulator>(options.voxelSizes[0], origin, withIntensity, withRgb);
  lod.droppedPoints += finest->outOfRange();

  const VoxelAccumulator* previous = finest.get();
  std::unique_ptr<VoxelAccumulator> coarser;
  for (std::size_t i = 0; i < options.voxelSizes.size(); ++i) {
    job.throwIfCancelled();
    if (i > 0) {
      // Same origin for every level: with integer size ratios the voxels nest exactly.
      auto next =
          std::make_unique<VoxelAccumulator>(options.voxelSizes[i], origin, withIntensity, withRgb);
      next->addFiner(*previous);
      coarser = std::move(next);  // the level before it is no longer needed after this
      previous = coarser.get();
      if (i == 1) finest.reset();
    }
    SceneLodLevel level;
    level.voxelSize = options.voxelSizes[i];
    level.voxelCount = previous->voxelCount();
    level.cloud = previous->centroids(options.maxPointsPerLevel);
    lod.levels.push_back(std::move(level));
    job.reportProgress(0.9 + 0.1 * double(i + 1) / double(options.voxelSizes.size()),
                       "building coarser levels");
  }
  return lod;
}

SceneLod openSceneLod(const std::filesystem::path& source, const SceneLodOptions& options,
                      JobContext& job) {
  checkOptions(options);
  if (!options.useCache) return buildSceneLod(source, options, job);
  const SceneLodSourceStamp stamp = stampOf(source);
  const std::filesystem::path cache = sceneLodCachePath(source, options);
  if (auto cached = readSceneLodCache(cache, stamp, options)) {
    cached->source = source;
    job.reportProgress(1, "scene map levels from cache");
    return std::move(*cached);
  }
  SceneLod lod = buildSceneLod(source, options, job);
  try {
    writeFileAtomic(cache, encodeSceneLodCache(lod, stamp, options));
    lod.cachePath = cache;
  } catch (const Error& e) {
    log::warning("scene LOD cache not written: ", e.what());
  }
  return lod;
}

}  // namespace s4d
