#pragma once
// The text header of a PLY file: format, elements in file order, their properties.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/pointcloud/channel_map.h"
#include "core/pointcloud/scalar_type.h"

namespace s4d {

enum class PlyEncoding { Ascii, BinaryLittleEndian, BinaryBigEndian };
const char* plyEncodingName(PlyEncoding e);

struct PlyProperty {
  std::string name;
  ScalarType type = ScalarType::F32;  // the item type for lists
  bool isList = false;
  ScalarType countType = ScalarType::U8;  // lists only
  std::size_t offset = 0;                 // in a record, when the element has no lists
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  bool hasLists = false;
  std::size_t recordBytes = 0;  // when !hasLists
  const PlyProperty* property(std::string_view name) const;
};

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::BinaryLittleEndian;
  std::vector<PlyElement> elements;
  std::size_t dataOffset = 0;
  const PlyElement* element(std::string_view name) const;
};

PlyHeader parsePlyHeader(const std::string& file, std::string_view bytes);

// Channels of a list-free vertex element, laid out as records of element.recordBytes:
// x y z, intensity / scalar_intensity, ring, time / timestamp, red green blue.
ChannelMap plyVertexChannelMap(const std::string& file, const PlyElement& vertex,
                               PlyEncoding encoding);

}  // namespace s4d
