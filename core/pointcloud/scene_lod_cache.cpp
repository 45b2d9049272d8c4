#include "core/pointcloud/scene_lod_cache.h"

#include <sys/stat.h>

#include <cstring>

#include "core/base/error.h"
#include "core/base/limits.h"
#include "core/base/log.h"
#include "core/pointcloud/file_buffer.h"

namespace s4d {
namespace {

constexpr char kMagic[8] = {'S', '4', 'D', 'L', 'O', 'D', '\r', '\n'};
constexpr std::uint32_t kVersion = 1;

template <typename T>
void put(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <typename T>
void putArray(std::string& out, const std::vector<T>& v) {
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

// Bounds-checked reader; any failure means "no valid cache".
class Reader {
 public:
  Reader(const std::uint8_t* p, std::size_t n) : p_(p), end_(p + n) {}
  template <typename T>
  bool get(T& v) {
    if (sizeof(T) > std::size_t(end_ - p_)) return false;
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
    return true;
  }
  bool bytes(void* dst, std::size_t n) {
    if (n > std::size_t(end_ - p_)) return false;
    std::memcpy(dst, p_, n);
    p_ += n;
    return true;
  }
  std::size_t remaining() const { return std::size_t(end_ - p_); }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

struct LevelInfo {
  float size;
  std::uint64_t voxels, points;
  std::uint8_t intensity, rgb;
};

}  // namespace

SceneLodSourceStamp stampOf(const std::filesystem::path& source) {
  struct stat st {};
  if (::stat(source.c_str(), &st) != 0) throw FormatError(source.string(), "cannot open");
  SceneLodSourceStamp s;
  std::error_code ec;
  s.path = std::filesystem::absolute(source, ec).lexically_normal().string();
  s.size = static_cast<std::uint64_t>(st.st_size);
  s.mtimeNs = std::int64_t(st.st_mtim.tv_sec) * 1'000'000'000 + st.st_mtim.tv_nsec;
  return s;
}

std::string encodeSceneLodCache(const SceneLod& lod, const SceneLodSourceStamp& stamp,
                                const SceneLodOptions& options) {
  std::string out(kMagic, sizeof(kMagic));
  put(out, kVersion);
  put(out, std::uint32_t(lod.levels.size()));
  put(out, stamp.size);
  put(out, stamp.mtimeNs);
  put(out, std::uint32_t(stamp.path.size()));
  out += stamp.path;
  put(out, std::uint64_t(options.maxPointsPerLevel));
  put(out, lod.sourcePoints);
  put(out, lod.droppedPoints);
  for (const auto& l : lod.levels) {
    put(out, l.voxelSize);
    put(out, std::uint64_t(l.voxelCount));
    put(out, std::uint64_t(l.cloud.size()));
    put(out, std::uint8_t(l.cloud.hasIntensity()));
    put(out, std::uint8_t(l.cloud.hasRgb()));
  }
  for (const auto& l : lod.levels) {
    putArray(out, l.cloud.xyz);
    putArray(out, l.cloud.intensity);
    putArray(out, l.cloud.rgb);
  }
  put(out, std::uint64_t(out.size() + 8));
  return out;
}

std::optional<SceneLod> readSceneLodCache(const std::filesystem::path& cacheFile,
                                          const SceneLodSourceStamp& stamp,
                                          const SceneLodOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(cacheFile, ec)) return std::nullopt;
  FileBuffer file;
  try {
    file = readFileBuffer(cacheFile);
  } catch (const FormatError& e) {
    log::warning("scene LOD cache unreadable, rebuilding: ", e.what());
    return std::nullopt;
  }
  auto reject = [&](const char* why) -> std::optional<SceneLod> {
    log::info("scene LOD cache ", cacheFile.string(), " not used: ", why);
    return std::nullopt;
  };
  if (file.size < sizeof(kMagic) + 8 || std::memcmp(file.begin(), kMagic, sizeof(kMagic)) != 0)
    return reject("not a cache file");
  std::uint64_t trailer = 0;
  std::memcpy(&trailer, file.begin() + file.size - 8, 8);
  if (trailer != file.size) return reject("truncated");
  Reader r(file.begin() + sizeof(kMagic), file.size - sizeof(kMagic) - 8);
  std::uint32_t version = 0, levels = 0, pathLen = 0;
  std::uint64_t size = 0, cap = 0;
  std::int64_t mtime = 0;
  SceneLod lod;
  if (!r.get(version) || version != kVersion) return reject("other version");
  if (!r.get(levels) || !r.get(size) || !r.get(mtime) || !r.get(pathLen) || pathLen > r.remaining())
    return reject("bad header");
  std::string path(pathLen, '\0');
  r.bytes(path.data(), pathLen);
  if (path != stamp.path || size != stamp.size || mtime != stamp.mtimeNs)
    return reject("source changed");
  if (!r.get(cap) || cap != options.maxPointsPerLevel || levels != options.voxelSizes.size())
    return reject("options changed");
  if (!r.get(lod.sourcePoints) || !r.get(lod.droppedPoints)) return reject("bad header");
  std::vector<LevelInfo> info(levels);
  for (std::uint32_t i = 0; i < levels; ++i) {
    LevelInfo& l = info[i];
    if (!r.get(l.size) || !r.get(l.voxels) || !r.get(l.points) || !r.get(l.intensity) ||
        !r.get(l.rgb))
      return reject("bad level table");
    if (l.size != options.voxelSizes[i]) return reject("options changed");
    const std::uint64_t perPoint = 12 + (l.intensity ? 4 : 0) + (l.rgb ? 4 : 0);
    if (l.points > limits::kMaxPointsPerCloud || l.points * perPoint > r.remaining())
      return reject("level sizes exceed the file");
  }
  for (const LevelInfo& l : info) {
    SceneLodLevel level;
    level.voxelSize = l.size;
    level.voxelCount = l.voxels;
    level.cloud.xyz.resize(l.points);
    if (!r.bytes(level.cloud.xyz.data(), l.points * 12)) return reject("truncated level");
    if (l.intensity) {
      level.cloud.intensity.resize(l.points);
      if (!r.bytes(level.cloud.intensity.data(), l.points * 4)) return reject("truncated level");
    }
    if (l.rgb) {
      level.cloud.rgb.resize(l.points);
      if (!r.bytes(level.cloud.rgb.data(), l.points * 4)) return reject("truncated level");
    }
    lod.levels.push_back(std::move(level));
  }
  if (r.remaining() != 0) return reject("trailing bytes");
  lod.fromCache = true;
  lod.cachePath = cacheFile;
  return lod;
}

}  // namespace s4d
