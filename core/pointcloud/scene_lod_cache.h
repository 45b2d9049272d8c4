#pragma once
// The on-disk cache of scene levels of detail (.s4dlod), little-endian:
//   "S4DLOD\r\n" magic, u32 version, u32 level count, u64 source size, i64 source mtime (ns),
//   u32 path length + absolute source path, u64 max points per level, u64 source points,
//   u64 dropped points, per level: f32 voxel size, u64 voxel count, u64 points, u8 intensity,
//   u8 rgb; then per level: xyz (f32 x 3 x points), intensity (f32), rgb (u32);
//   u64 total file size as a trailer (detects a truncated cache).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "core/pointcloud/scene_lod.h"

namespace s4d {

struct SceneLodSourceStamp {
  std::string path;  // absolute
  std::uint64_t size = 0;
  std::int64_t mtimeNs = 0;
};

// Throws FormatError when the source cannot be stat'ed.
SceneLodSourceStamp stampOf(const std::filesystem::path& source);

std::string encodeSceneLodCache(const SceneLod& lod, const SceneLodSourceStamp& stamp,
                                const SceneLodOptions& options);

// The cached levels when the file exists, is intact and matches stamp and options;
// empty otherwise (a corrupt cache is simply rebuilt).
std::optional<SceneLod> readSceneLodCache(const std::filesystem::path& cacheFile,
                                          const SceneLodSourceStamp& stamp,
                                          const SceneLodOptions& options);

}  // namespace s4d
