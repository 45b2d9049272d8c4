#pragma once
// Reads a PCD or PLY point cloud in chunks of points, so a scene map of tens of millions of
// points never needs all its attributes in memory at once. Binary PCD and binary PLY are
// streamed from disk; other encodings (ascii, binary_compressed) are decoded whole and then
// handed out in chunks.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

#include "core/model/point_cloud.h"
#include "core/pointcloud/channel_map.h"

namespace s4d {

struct PointStreamOptions {
  bool withRingAndTime = false;  // maps rarely need them; skipping saves the conversion
  bool dropNaN = true;           // remove points with a non-finite coordinate
};

class PointStream {
 public:
  // Throws FormatError for an unknown extension, a bad header or a truncated file.
  explicit PointStream(const std::filesystem::path& path, PointStreamOptions options = {});
  ~PointStream();

  std::uint64_t totalPoints() const { return total_; }
  std::uint64_t pointsRead() const { return position_; }
  bool streamsFromDisk() const { return whole_ == nullptr; }
  bool hasIntensity() const { return map_.intensity.present; }
  bool hasRgb() const { return map_.hasColour(); }

  // Replaces `chunk` with the next up to maxPoints points (fewer when NaNs are dropped).
  // Returns false once every point was read.
  bool next(PointCloud& chunk, std::size_t maxPoints);
  // Points removed so far for non-finite coordinates.
  std::uint64_t droppedNaN() const { return dropped_; }

 private:
  std::string name_;
  PointStreamOptions options_;
  ChannelMap map_;
  std::uint64_t total_ = 0, position_ = 0, dropped_ = 0;
  std::size_t recordBytes_ = 0;
  std::ifstream in_;
  std::vector<std::uint8_t> buffer_;
  std::unique_ptr<PointCloud> whole_;  // non-streamable encodings
};

}  // namespace s4d
