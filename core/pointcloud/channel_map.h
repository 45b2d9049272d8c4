#pragma once
// Where each PointCloud channel lives in a block of file records: shared by the PCD and PLY
// readers (and their chunked streams), so both convert with the same strided loops.

#include <cstddef>
#include <cstdint>

#include "core/model/point_cloud.h"
#include "core/pointcloud/scalar_type.h"

namespace s4d {

struct ChannelSource {
  bool present = false;
  std::size_t offset = 0;  // bytes from the block start to the value of record 0
  std::size_t stride = 0;  // bytes from one record's value to the next
  ScalarType type = ScalarType::F32;
};

struct ChannelMap {
  ChannelSource x, y, z;
  ChannelSource intensity, ring, time;
  ChannelSource rgbPacked;         // PCD rgb/rgba: 4 bytes, float or uint32, bits kept
  ChannelSource red, green, blue;  // PLY: one value per colour component
  double timeScale = 1.0;          // integer time fields are nanoseconds -> 1e-9
  bool swapBytes = false;          // big-endian data

  bool hasXyz() const { return x.present && y.present && z.present; }
  bool hasColour() const {
    return rgbPacked.present || (red.present && green.present && blue.present);
  }
};

// Sizes the channels of `cloud` that `map` provides to n points (others are cleared).
void resizeCloudFor(const ChannelMap& map, std::size_t n, PointCloud& cloud);

// Converts records [first, first + n) of the block at `base` into cloud points
// [outOffset, outOffset + n). The cloud must already be sized (resizeCloudFor).
void fillCloud(const ChannelMap& map, const std::uint8_t* base, std::size_t first, std::size_t n,
               PointCloud& cloud, std::size_t outOffset);

// Removes points whose x, y or z is not finite (organized clouds mark holes with NaN),
// keeping the other channels aligned. Returns how many were removed.
std::size_t dropNonFinitePoints(PointCloud& cloud);

}  // namespace s4d
