#pragma once
// The text header of a PCD file (v0.6 / v0.7), checked for consistency: FIELDS, SIZE, TYPE
// and COUNT agree, SIZE fits TYPE, POINTS = WIDTH * HEIGHT.

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/pointcloud/channel_map.h"
#include "core/pointcloud/scalar_type.h"

namespace s4d {

enum class PcdEncoding { Ascii, Binary, BinaryCompressed };
const char* pcdEncodingName(PcdEncoding e);

struct PcdField {
  std::string name;
  ScalarType type = ScalarType::F32;
  std::uint32_t count = 1;
  std::size_t offset = 0;  // byte offset inside one point record
  std::size_t bytes() const { return scalarSize(type) * count; }
};

struct PcdHeader {
  std::string version = "0.7";
  std::vector<PcdField> fields;
  std::uint64_t width = 0;
  std::uint64_t height = 1;
  std::uint64_t points = 0;
  std::array<double, 7> viewpoint{0, 0, 0, 1, 0, 0, 0};  // tx ty tz qw qx qy qz
  PcdEncoding encoding = PcdEncoding::Binary;
  std::size_t dataOffset = 0;  // first byte after the DATA line
  std::size_t pointBytes = 0;  // bytes of one point record

  bool organized() const { return height > 1; }
  const PcdField* field(std::string_view name) const;
};

// Parses the header at the start of `bytes` (the header and possibly more). `file` names the
// source in errors. Throws FormatError on any inconsistency.
PcdHeader parsePcdHeader(const std::string& file, std::string_view bytes);
// Reads only as much of the file as the header needs.
PcdHeader readPcdHeader(const std::filesystem::path& path);

// Where the PointCloud channels are in the decoded data: `fieldMajor` is the layout of
// binary_compressed (each field's values for all points stored one after another),
// otherwise records of pointBytes (binary, and ascii after conversion).
ChannelMap pcdChannelMap(const std::string& file, const PcdHeader& header, bool fieldMajor);

}  // namespace s4d
