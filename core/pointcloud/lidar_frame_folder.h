#pragma once
// A folder of LiDAR frames, one PCD per frame, named by capture time: "%.3f" of the time in
// seconds with '.' -> '_' (SLOPER4D lidar_frames_rot/1634710215_123.pcd). Listing reads only
// the directory, never the files; frames load lazily through a bounded, thread-safe cache.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/model/point_cloud.h"
#include "core/pointcloud/frame_cache.h"
#include "core/pointcloud/pcd.h"

namespace s4d {

// Time of a frame from its file stem. Accepts "1634710215_123", "1634710215.123", plain
// integers ("000042"), and date-times "2021-10-26-16-21-29-468" (read as UTC). Empty if the
// name is none of these.
std::optional<double> parseFrameTime(std::string_view stem);
// "1634710215_123.pcd" for 1634710215.1234.
std::string frameFileName(double timeSeconds);
// Writes `cloud` as dir/frameFileName(time) and returns the path.
std::filesystem::path writeLidarFrame(const std::filesystem::path& dir, double timeSeconds,
                                      const PointCloud& cloud, const PcdWriteOptions& options = {});

struct LidarFrameFolderOptions {
  std::size_t cacheBytes = std::size_t(1) << 30;  // loaded frames kept in memory
  PcdReadOptions read;                            // how each frame is decoded
};

struct LidarFrameEntry {
  double time = 0;
  std::filesystem::path path;
};

class LidarFrameFolder {
 public:
  // Lists dir/*.pcd sorted by the time in the name (ties by name). Files whose names carry no
  // time are skipped and listed in skippedNames(). Throws FormatError if dir is unreadable.
  explicit LidarFrameFolder(const std::filesystem::path& dir, LidarFrameFolderOptions options = {});
  LidarFrameFolder(const LidarFrameFolder&) = delete;  // the cache's loader points at this
  LidarFrameFolder& operator=(const LidarFrameFolder&) = delete;

  const std::filesystem::path& directory() const { return dir_; }
  std::size_t size() const { return frames_.size(); }
  bool empty() const { return frames_.empty(); }
  const LidarFrameEntry& entry(std::size_t index) const { return frames_.at(index); }
  double time(std::size_t index) const { return frames_.at(index).time; }
  const std::vector<LidarFrameEntry>& entries() const { return frames_; }
  std::vector<std::filesystem::path> paths() const;  // the entries' paths, in time order
  const std::vector<std::string>& skippedNames() const { return skipped_; }

  // Index of the frame whose time is nearest to t (the earlier one on a tie). Throws
  // InvalidArgument when the folder is empty.
  std::size_t nearestIndex(double t) const;

  // The decoded frame (from the cache when present). Throws FormatError for a bad file.
  std::shared_ptr<const PointCloud> frame(std::size_t index) const;
  FrameCache& cache() const { return *cache_; }

 private:
  std::filesystem::path dir_;
  LidarFrameFolderOptions options_;
  std::vector<LidarFrameEntry> frames_;
  std::vector<std::string> skipped_;
  std::unique_ptr<FrameCache> cache_;
};

}  // namespace s4d
