#pragma once
// Levels of detail of a scene map (PLY or PCD, possibly tens of millions of points): voxel
// grids of increasing size (centroid per voxel), built once by streaming through the file,
// then cached on disk so reopening the map is fast. The cache is rebuilt when the source's
// size or modification time, or the options, change.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/base/job.h"
#include "core/model/point_cloud.h"

namespace s4d {

struct SceneLodOptions {
  std::vector<float> voxelSizes{0.05f, 0.1f, 0.2f, 0.4f};  // metres, ascending
  std::size_t maxPointsPerLevel = 4'000'000;               // levels above it are evenly subsampled
  std::size_t chunkPoints = 1 << 20;                       // points read per step while streaming
  std::filesystem::path cacheDir;  // empty: $XDG_CACHE_HOME (or ~/.cache)/sloper4d-studio/lod
  bool useCache = true;
};

struct SceneLodLevel {
  float voxelSize = 0;
  std::size_t voxelCount = 0;  // occupied voxels before the per-level cap
  PointCloud cloud;            // xyz, plus intensity and rgb when the source has them
};

struct SceneLod {
  std::filesystem::path source;
  std::uint64_t sourcePoints = 0;
  std::uint64_t droppedPoints = 0;    // non-finite or beyond the voxel key range
  std::vector<SceneLodLevel> levels;  // finest first
  bool fromCache = false;
  std::filesystem::path cachePath;  // where it was read from / written to (may be empty)
};

// Builds the levels from the source (no cache). Reports progress and honours cancel
// (throws Cancelled). Throws FormatError for a bad source, InvalidArgument for bad options.
SceneLod buildSceneLod(const std::filesystem::path& source, const SceneLodOptions& options,
                       JobContext& job);

// Reads the cache when it is valid for this source and these options, else builds and
// writes it (a cache that cannot be written only logs a warning).
SceneLod openSceneLod(const std::filesystem::path& source, const SceneLodOptions& options,
                      JobContext& job);

// The cache file used for this source.
std::filesystem::path sceneLodCachePath(const std::filesystem::path& source,
                                        const SceneLodOptions& options);

}  // namespace s4d
