#include "core/pointcloud/pcd.h"

#include <cstring>
#include <memory>

#include "core/base/error.h"
#include "core/base/limits.h"
#include "core/pointcloud/file_buffer.h"
#include "core/pointcloud/lzf.h"
#include "core/pointcloud/pcd_ascii.h"
#include "core/pointcloud/scratch_buffer.h"

namespace s4d {
namespace {

std::uint32_t readU32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

void decodeBinary(const std::string& name, const PcdHeader& h, const std::uint8_t* data,
                  std::size_t available, PointCloud& cloud) {
  const std::uint64_t expected = h.points * h.pointBytes;
  if (available < expected)
    throw FormatError(name, "binary data section has " + std::to_string(available) +
                                " bytes but POINTS " + std::to_string(h.points) + " x " +
                                std::to_string(h.pointBytes) + " bytes per point needs " +
                                std::to_string(expected) + " (truncated file or lying header)");
  const ChannelMap map = pcdChannelMap(name, h, false);
  resizeCloudFor(map, h.points, cloud);
  fillCloud(map, data, 0, h.points, cloud, 0);
}

void decodeCompressed(const std::string& name, const PcdHeader& h, const std::uint8_t* data,
                      std::size_t available, PointCloud& cloud) {
  if (available < 8)
    throw FormatError(name, "binary_compressed data section has " + std::to_string(available) +
                                " bytes, less than its 8-byte size header (truncated)");
  const std::uint32_t compressed = readU32(data);
  const std::uint32_t uncompressed = readU32(data + 4);
  const std::uint64_t expected = h.points * h.pointBytes;
  if (uncompressed != expected)
    throw FormatError(name, "binary_compressed uncompressed size is " +
                                std::to_string(uncompressed) + " bytes but POINTS " +
                                std::to_string(h.points) + " x " + std::to_string(h.pointBytes) +
                                " bytes per point needs " + std::to_string(expected));
  if (compressed > available - 8)
    throw FormatError(name, "binary_compressed data claims " + std::to_string(compressed) +
                                " compressed bytes but only " + std::to_string(available - 8) +
                                " follow (truncated file)");
  // One 3-byte LZF back reference expands to at most 264 bytes: a larger claim is a lie,
  // refused before allocating the output.
  if (uncompressed / 88 > compressed + 1)
    throw FormatError(name, "binary_compressed uncompressed size " + std::to_string(uncompressed) +
                                " cannot come from " + std::to_string(compressed) +
                                " compressed bytes (lying header)");
  limits::checkAllocation(name, uncompressed, 1, "binary_compressed uncompressed size");
  const ChannelMap map = pcdChannelMap(name, h, true);
  if (expected == 0) {
    resizeCloudFor(map, 0, cloud);
    return;
  }
  ScratchBuffer raw(uncompressed);
  if (!lzfDecompress(data + 8, compressed, raw.data(), uncompressed))
    throw FormatError(name, "binary_compressed data is corrupt (LZF stream does not decode to " +
                                std::to_string(uncompressed) + " bytes)");
  resizeCloudFor(map, h.points, cloud);
  fillCloud(map, raw.data(), 0, h.points, cloud, 0);
}

}  // namespace

PcdReadResult decodePcd(const std::string& name, const std::uint8_t* data, std::size_t size,
                        const PcdReadOptions& options) {
  PcdReadResult result;
  result.header = parsePcdHeader(name, std::string_view(reinterpret_cast<const char*>(data), size));
  const PcdHeader& h = result.header;
  const std::uint8_t* body = data + h.dataOffset;
  const std::size_t available = size - h.dataOffset;
  switch (h.encoding) {
    case PcdEncoding::Binary:
      decodeBinary(name, h, body, available, result.cloud);
      break;
    case PcdEncoding::BinaryCompressed:
      decodeCompressed(name, h, body, available, result.cloud);
      break;
    case PcdEncoding::Ascii: {
      const std::vector<std::uint8_t> records = pcdAsciiToRecords(name, h, body, available);
      const ChannelMap map = pcdChannelMap(name, h, false);
      resizeCloudFor(map, h.points, result.cloud);
      fillCloud(map, records.data(), 0, h.points, result.cloud, 0);
      break;
    }
  }
  if (options.dropNaN) result.droppedNaN = dropNonFinitePoints(result.cloud);
  return result;
}

PcdReadResult readPcd(const std::filesystem::path& path, const PcdReadOptions& options) {
  return withFileBytes(path, [&](const std::uint8_t* data, std::size_t size) {
    return decodePcd(path.string(), data, size, options);
  });
}

}  // namespace s4d
