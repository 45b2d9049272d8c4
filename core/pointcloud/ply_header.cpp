#include "core/pointcloud/ply_header.h"

#include <bit>
#include <charconv>

#include "core/base/error.h"
#include "core/base/limits.h"

namespace s4d {
namespace {

constexpr std::size_t kMaxHeaderBytes = 1 << 20;

std::vector<std::string_view> splitWords(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

}  // namespace

const char* plyEncodingName(PlyEncoding e) {
  switch (e) {
    case PlyEncoding::Ascii:
      return "ascii";
    case PlyEncoding::BinaryLittleEndian:
      return "binary_little_endian";
    case PlyEncoding::BinaryBigEndian:
      return "binary_big_endian";
  }
  return "?";
}

const PlyProperty* PlyElement::property(std::string_view n) const {
  for (const auto& p : properties)
    if (p.name == n) return &p;
  return nullptr;
}

const PlyElement* PlyHeader::element(std::string_view n) const {
  for (const auto& e : elements)
    if (e.name == n) return &e;
  return nullptr;
}

PlyHeader parsePlyHeader(const std::string& file, std::string_view bytes) {
  if (bytes.empty()) throw FormatError(file, "empty file");
  if (bytes.substr(0, 3) != "ply" || (bytes.size() > 3 && bytes[3] != '\n' && bytes[3] != '\r'))
    throw FormatError(file, "not a PLY file (no 'ply' magic line)");
  PlyHeader h;
  bool haveFormat = false, haveEnd = false;
  std::size_t pos = 0, lineNo = 0;
  const std::size_t limit = std::min(bytes.size(), kMaxHeaderBytes);
  while (pos < limit && !haveEnd) {
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos || end >= limit) break;
    std::string_view line = bytes.substr(pos, end - pos);
    pos = end + 1;
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const auto w = splitWords(line);
    if (w.empty() || lineNo == 1) continue;
    auto lineError = [&](const std::string& what) {
      return FormatError(file, "header line " + std::to_string(lineNo) + ": " + what);
    };
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (w.size() < 2) throw lineError("format without a name");
      if (w[1] == "ascii")
        h.encoding = PlyEncoding::Ascii;
      else if (w[1] == "binary_little_endian")
        h.encoding = PlyEncoding::BinaryLittleEndian;
      else if (w[1] == "binary_big_endian")
        h.encoding = PlyEncoding::BinaryBigEndian;
      else
        throw lineError("unknown format '" + std::string(w[1]) + "'");
      haveFormat = true;
    } else if (w[0] == "element") {
      if (w.size() != 3) throw lineError("element needs a name and a count");
      PlyElement e;
      e.name = std::string(w[1]);
      const auto r = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
      if (r.ec != std::errc() || r.ptr != w[2].data() + w[2].size())
        throw lineError("element count '" + std::string(w[2]) + "' is not a number");
      if (e.count > limits::kMaxPointsPerCloud)
        throw lineError("element '" + e.name + "' count " + std::to_string(e.count) +
                        " exceeds the limit of " + std::to_string(limits::kMaxPointsPerCloud));
      h.elements.push_back(std::move(e));
    } else if (w[0] == "property") {
      if (h.elements.empty()) throw lineError("property before any element");
      PlyElement& e = h.elements.back();
      PlyProperty p;
      if (w.size() == 5 && w[1] == "list") {
        const auto ct = plyScalarType(w[2]);
        const auto it = plyScalarType(w[3]);
        if (!ct || !it || !isInteger(*ct))
          throw lineError("bad list types '" + std::string(w[2]) + " " + std::string(w[3]) + "'");
        p.isList = true;
        p.countType = *ct;
        p.type = *it;
        p.name = std::string(w[4]);
        e.hasLists = true;
      } else if (w.size() == 3) {
        const auto t = plyScalarType(w[1]);
        if (!t) throw lineError("unknown property type '" + std::string(w[1]) + "'");
        p.type = *t;
        p.name = std::string(w[2]);
        p.offset = e.recordBytes;
        e.recordBytes += scalarSize(p.type);
      } else {
        throw lineError("malformed property line");
      }
      e.properties.push_back(std::move(p));
    } else if (w[0] == "end_header") {
      haveEnd = true;
      h.dataOffset = pos;
    } else {
      throw lineError("unexpected header line '" + std::string(line.substr(0, 40)) + "'");
    }
  }
  if (!haveEnd) throw FormatError(file, "no end_header line in the PLY header");
  if (!haveFormat) throw FormatError(file, "no format line in the PLY header");
  return h;
}

ChannelMap plyVertexChannelMap(const std::string& file, const PlyElement& vertex,
                               PlyEncoding encoding) {
  ChannelMap map;
  map.swapBytes =
      (encoding == PlyEncoding::BinaryBigEndian) == (std::endian::native == std::endian::little);
  if (encoding == PlyEncoding::Ascii) map.swapBytes = false;  // records are built natively
  for (const auto& p : vertex.properties) {
    ChannelSource src{true, p.offset, vertex.recordBytes, p.type};
    const std::string& n = p.name;
    if (n == "x")
      map.x = src;
    else if (n == "y")
      map.y = src;
    else if (n == "z")
      map.z = src;
    else if (n == "intensity" || n == "scalar_intensity" || n == "scalar_Intensity")
      map.intensity = src;
    else if (n == "ring")
      map.ring = src;
    else if ((n == "time" || n == "timestamp" || n == "t") && !map.time.present) {
      map.time = src;
      map.timeScale = isInteger(p.type) ? 1e-9 : 1.0;
    } else if (n == "red" || n == "diffuse_red")
      map.red = src;
    else if (n == "green" || n == "diffuse_green")
      map.green = src;
    else if (n == "blue" || n == "diffuse_blue")
      map.blue = src;
  }
  if (!map.hasXyz()) throw FormatError(file, "vertex element has no x, y and z properties");
  return map;
}

}  // namespace s4d
