#include "core/pointcloud/pcd_header.h"

#include <charconv>
#include <fstream>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/base/limits.h"

namespace s4d {
namespace {

constexpr std::size_t kMaxHeaderBytes = 1 << 20;
constexpr std::uint32_t kMaxFieldCount = 1 << 20;  // values per field (e.g. a 1024-bin histogram)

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

template <typename T>
T parseNumber(const std::string& file, std::size_t lineNo, std::string_view word,
              std::string_view key) {
  T v{};
  const auto r = std::from_chars(word.data(), word.data() + word.size(), v);
  if (r.ec != std::errc() || r.ptr != word.data() + word.size())
    throw FormatError(file, "header line " + std::to_string(lineNo) + ": " + std::string(key) +
                                " value '" + std::string(word) + "' is not a valid number");
  return v;
}

// Maps a field name onto a channel; ignores everything else.
void assignChannel(const std::string& file, const PcdField& f, const ChannelSource& src,
                   ChannelMap& map) {
  const std::string& n = f.name;
  auto need = [&](bool ok, const char* what) {
    if (!ok) throw FormatError(file, "field '" + n + "' " + what);
  };
  if (n == "x" || n == "y" || n == "z") {
    ChannelSource& dst = n == "x" ? map.x : n == "y" ? map.y : map.z;
    dst = src;
  } else if (n == "intensity") {
    map.intensity = src;
  } else if (n == "ring") {
    map.ring = src;
  } else if (n == "t" || n == "time" || n == "timestamp") {
    if (map.time.present) return;  // keep the first of several time fields
    map.time = src;
    // Integer times are nanoseconds (Ouster "t", Livox offsets); floats are seconds.
    map.timeScale = isInteger(f.type) ? 1e-9 : 1.0;
  } else if (n == "rgb" || n == "rgba") {
    need(scalarSize(f.type) == 4, "(packed colour) must have SIZE 4");
    map.rgbPacked = src;
  }
}

}  // namespace

const char* pcdEncodingName(PcdEncoding e) {
  switch (e) {
    case PcdEncoding::Ascii:
      return "ascii";
    case PcdEncoding::Binary:
      return "binary";
    case PcdEncoding::BinaryCompressed:
      return "binary_compressed";
  }
  return "?";
}

const PcdField* PcdHeader::field(std::string_view name) const {
  for (const auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

PcdHeader parsePcdHeader(const std::string& file, std::string_view bytes) {
  PcdHeader h;
  std::vector<std::string> names;
  std::vector<std::size_t> sizes;
  std::vector<char> types;
  std::vector<std::uint32_t> counts;
  bool haveWidth = false, haveHeight = false, havePoints = false, haveData = false;
  std::size_t pos = 0, lineNo = 0;
  const std::size_t limit = std::min(bytes.size(), kMaxHeaderBytes);
  while (pos < limit && !haveData) {
    std::size_t end = bytes.find('\n', pos);
    const bool lastLine = end == std::string_view::npos || end >= limit;
    if (lastLine) end = limit;
    std::string_view line = bytes.substr(pos, end - pos);
    pos = lastLine ? end : end + 1;
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const auto words = splitWords(line);
    if (words.empty() || words[0][0] == '#') continue;
    const std::string_view key = words[0];
    const std::size_t nargs = words.size() - 1;
    auto lineError = [&](const std::string& what) {
      return FormatError(file, "header line " + std::to_string(lineNo) + ": " + what);
    };
    if (key == "VERSION") {
      if (nargs >= 1) h.version = std::string(words[1]);
    } else if (key == "FIELDS" || key == "COLUMNS") {
      for (std::size_t i = 1; i < words.size(); ++i) names.emplace_back(words[i]);
    } else if (key == "SIZE") {
      for (std::size_t i = 1; i < words.size(); ++i)
        sizes.push_back(parseNumber<std::size_t>(file, lineNo, words[i], key));
    } else if (key == "TYPE") {
      for (std::size_t i = 1; i < words.size(); ++i) {
        if (words[i].size() != 1)
          throw lineError("TYPE '" + std::string(words[i]) + "' is not I, U or F");
        types.push_back(words[i][0]);
      }
    } else if (key == "COUNT") {
      for (std::size_t i = 1; i < words.size(); ++i)
        counts.push_back(parseNumber<std::uint32_t>(file, lineNo, words[i], key));
    } else if (key == "WIDTH" && nargs == 1) {
      h.width = parseNumber<std::uint64_t>(file, lineNo, words[1], key);
      haveWidth = true;
    } else if (key == "HEIGHT" && nargs == 1) {
      h.height = parseNumber<std::uint64_t>(file, lineNo, words[1], key);
      haveHeight = true;
    } else if (key == "POINTS" && nargs == 1) {
      h.points = parseNumber<std::uint64_t>(file, lineNo, words[1], key);
      havePoints = true;
    } else if (key == "VIEWPOINT") {
      if (nargs != 7) throw lineError("VIEWPOINT needs 7 values");
      for (int i = 0; i < 7; ++i)
        h.viewpoint[i] = parseNumber<double>(file, lineNo, words[i + 1], key);
    } else if (key == "DATA" && nargs == 1) {
      if (words[1] == "ascii")
        h.encoding = PcdEncoding::Ascii;
      else if (words[1] == "binary")
        h.encoding = PcdEncoding::Binary;
      else if (words[1] == "binary_compressed")
        h.encoding = PcdEncoding::BinaryCompressed;
      else
        throw lineError("unknown DATA encoding '" + std::string(words[1]) + "'");
      haveData = true;
      h.dataOffset = pos;
    } else {
      throw lineError("unexpected header line '" + std::string(line.substr(0, 40)) +
                      "' (not a PCD file?)");
    }
  }
  if (!haveData)
    throw FormatError(file, bytes.empty() ? "empty file" : "no DATA line in the PCD header");
  if (names.empty()) throw FormatError(file, "header has no FIELDS");
  if (sizes.size() != names.size())
    throw FormatError(file, "SIZE lists " + std::to_string(sizes.size()) + " values for " +
                                std::to_string(names.size()) + " FIELDS");
  if (types.size() != names.size())
    throw FormatError(file, "TYPE lists " + std::to_string(types.size()) + " values for " +
                                std::to_string(names.size()) + " FIELDS");
  if (counts.empty()) counts.assign(names.size(), 1);  // COUNT is optional
  if (counts.size() != names.size())
    throw FormatError(file, "COUNT lists " + std::to_string(counts.size()) + " values for " +
                                std::to_string(names.size()) + " FIELDS");
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto type = pcdScalarType(types[i], sizes[i]);
    if (!type)
      throw FormatError(file, "field '" + names[i] + "' has TYPE " + types[i] + " with SIZE " +
                                  std::to_string(sizes[i]) + ", which do not agree");
    if (counts[i] == 0 || counts[i] > kMaxFieldCount)
      throw FormatError(file, "field '" + names[i] + "' has COUNT " + std::to_string(counts[i]));
    PcdField f{names[i], *type, counts[i], h.pointBytes};
    h.pointBytes += f.bytes();
    h.fields.push_back(std::move(f));
  }
  // v0.6 and hand-written headers may leave out WIDTH/HEIGHT or POINTS: derive them.
  if (!haveHeight) h.height = 1;
  if (!haveWidth) h.width = (havePoints && h.height > 0) ? h.points / h.height : 0;
  if (!havePoints) h.points = h.width * h.height;
  const std::uint64_t maxPoints = limits::kMaxPointsPerCloud;
  if (h.points > maxPoints || h.width > maxPoints || h.height > maxPoints)
    throw FormatError(file, "POINTS " + std::to_string(h.points) + " (WIDTH " +
                                std::to_string(h.width) + " x HEIGHT " + std::to_string(h.height) +
                                ") exceeds the limit of " + std::to_string(maxPoints) + " points");
  if (h.width * h.height != h.points)  // no overflow: both factors are bounded above
    throw FormatError(file, "POINTS " + std::to_string(h.points) + " is not WIDTH " +
                                std::to_string(h.width) + " x HEIGHT " + std::to_string(h.height));
  return h;
}

PcdHeader readPcdHeader(const std::filesystem::path& path) {
  requireRegularFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError(path.string(), "cannot open");
  std::string buf(64 * 1024, '\0');
  in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
  buf.resize(static_cast<std::size_t>(in.gcount()));
  // Almost every header fits in 64 KiB; a longer one (many fields) gets up to kMaxHeaderBytes.
  if (buf.size() == 64 * 1024 && buf.find("\nDATA") == std::string::npos) {
    std::string more(kMaxHeaderBytes - buf.size(), '\0');
    in.read(more.data(), static_cast<std::streamsize>(more.size()));
    buf.append(more.data(), static_cast<std::size_t>(in.gcount()));
  }
  return parsePcdHeader(path.string(), buf);
}

ChannelMap pcdChannelMap(const std::string& file, const PcdHeader& header, bool fieldMajor) {
  ChannelMap map;
  std::size_t blockOffset = 0;
  for (const auto& f : header.fields) {
    ChannelSource src;
    src.present = true;
    src.type = f.type;
    src.offset = fieldMajor ? blockOffset : f.offset;
    src.stride = fieldMajor ? f.bytes() : header.pointBytes;
    blockOffset += f.bytes() * header.points;
    assignChannel(file, f, src, map);
  }
  if (!map.hasXyz()) throw FormatError(file, "PCD has no x, y and z fields");
  return map;
}

}  // namespace s4d
