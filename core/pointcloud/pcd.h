#pragma once
// PCD point-cloud files (PCL's format, v0.6/v0.7): DATA ascii, binary and binary_compressed,
// any FIELDS layout. Mapped channels: x y z, intensity (any numeric type), ring,
// t/time/timestamp (float seconds; integer fields are taken as nanoseconds), rgb/rgba
// (packed float or uint32). Other fields are skipped.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "core/model/point_cloud.h"
#include "core/pointcloud/pcd_header.h"

namespace s4d {

struct PcdReadOptions {
  // Organized clouds mark missing points with NaN; drop them (the count is reported).
  bool dropNaN = true;
};

struct PcdReadResult {
  PointCloud cloud;
  PcdHeader header;            // as in the file (WIDTH/HEIGHT before any NaN drop)
  std::size_t droppedNaN = 0;  // points removed because x, y or z was not finite
};

// Throws FormatError naming the file on any bad input (truncated data, lying header, ...).
PcdReadResult readPcd(const std::filesystem::path& path, const PcdReadOptions& options = {});
// The same from bytes already in memory; `name` is used in error messages.
PcdReadResult decodePcd(const std::string& name, const std::uint8_t* data, std::size_t size,
                        const PcdReadOptions& options = {});

struct PcdWriteOptions {
  PcdEncoding encoding = PcdEncoding::Binary;
  // Organized layout; 0 x 0 writes an unorganized cloud (WIDTH = size, HEIGHT = 1).
  std::uint32_t width = 0;
  std::uint32_t height = 0;
};

// Writes the channels the cloud has: x y z (F4), intensity (F4), ring (U2), timestamp (F8),
// rgb (packed: F4 in binary encodings as PCL writes it, U4 in ascii so the text is exact).
// The file is replaced atomically. Throws InvalidArgument on inconsistent channel sizes.
void writePcd(const std::filesystem::path& path, const PointCloud& cloud,
              const PcdWriteOptions& options = {});
std::string encodePcd(const PointCloud& cloud, const PcdWriteOptions& options = {});

}  // namespace s4d
