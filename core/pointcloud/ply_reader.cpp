#include "core/pointcloud/ply.h"

#include <charconv>
#include <cmath>
#include <cstring>

#include "core/base/error.h"
#include "core/base/limits.h"
#include "core/pointcloud/file_buffer.h"

namespace s4d {
namespace {

using Faces = std::vector<std::array<std::uint32_t, 3>>;

// Reads values from the data section, binary or ascii, with errors that name the file.
class DataCursor {
 public:
  DataCursor(const std::string& file, const PlyHeader& h, const std::uint8_t* p, std::size_t n)
      : file_(file), ascii_(h.encoding == PlyEncoding::Ascii), p_(p), end_(p + n) {
    swap_ = (h.encoding == PlyEncoding::BinaryBigEndian) ==
            (std::endian::native == std::endian::little);
  }
  bool ascii() const { return ascii_; }
  bool swap() const { return swap_; }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  const std::uint8_t* take(std::size_t n, const std::string& what) {
    if (n > remaining())
      throw FormatError(file_, what + " needs " + std::to_string(n) + " bytes but only " +
                                   std::to_string(remaining()) + " remain (truncated file)");
    const std::uint8_t* at = p_;
    p_ += n;
    return at;
  }
  // One value of `type` as double (binary) or the next token (ascii).
  double value(ScalarType type, const std::string& what) {
    if (!ascii_) {
      double v = 0;
      convertStrided(type, take(scalarSize(type), what), 0, 1, &v, 1, swap_);
      return v;
    }
    const char* b = reinterpret_cast<const char*>(p_);
    const char* e = reinterpret_cast<const char*>(end_);
    while (b < e && (*b == ' ' || *b == '\t' || *b == '\n' || *b == '\r')) ++b;
    const char* t = b;
    while (t < e && *t != ' ' && *t != '\t' && *t != '\n' && *t != '\r') ++t;
    if (b == t) throw FormatError(file_, what + ": unexpected end of ascii data (truncated file)");
    double v = 0;
    const auto r = std::from_chars(b, t, v);
    if (r.ptr != t || (r.ec != std::errc() && r.ec != std::errc::result_out_of_range))
      throw FormatError(file_, what + ": '" + std::string(b, t) + "' is not a number");
    p_ = reinterpret_cast<const std::uint8_t*>(t);
    return v;
  }

 private:
  const std::string& file_;
  bool ascii_;
  bool swap_ = false;
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

template <typename T>
void storeAs(double v, std::uint8_t* out) {
  const T t = static_cast<T>(v);
  std::memcpy(out, &t, sizeof(T));
}

void storeScalar(ScalarType type, double v, std::uint8_t* out) {
  switch (type) {
    case ScalarType::I8:
      return storeAs<std::int8_t>(v, out);
    case ScalarType::U8:
      return storeAs<std::uint8_t>(v, out);
    case ScalarType::I16:
      return storeAs<std::int16_t>(v, out);
    case ScalarType::U16:
      return storeAs<std::uint16_t>(v, out);
    case ScalarType::I32:
      return storeAs<std::int32_t>(v, out);
    case ScalarType::U32:
      return storeAs<std::uint32_t>(v, out);
    case ScalarType::I64:
      return storeAs<std::int64_t>(v, out);
    case ScalarType::U64:
      return storeAs<std::uint64_t>(v, out);
    case ScalarType::F32:
      return storeAs<float>(v, out);
    case ScalarType::F64:
      return storeAs<double>(v, out);
  }
}

void readVertices(const std::string& file, const PlyHeader& h, const PlyElement& e, DataCursor& cur,
                  PointCloud& cloud) {
  if (e.hasLists) throw FormatError(file, "vertex element with list properties is not supported");
  const ChannelMap map = plyVertexChannelMap(file, e, h.encoding);
  limits::checkAllocation(file, e.count, e.recordBytes, "element vertex");
  if (!cur.ascii()) {
    const std::uint8_t* block = cur.take(
        e.count * e.recordBytes, "element vertex (" + std::to_string(e.count) + " vertices)");
    resizeCloudFor(map, e.count, cloud);
    fillCloud(map, block, 0, e.count, cloud, 0);
    return;
  }
  if (e.count * e.properties.size() > cur.remaining())
    throw FormatError(file, "ascii data is too short for " + std::to_string(e.count) + " vertices");
  std::vector<std::uint8_t> records(e.count * e.recordBytes);
  for (std::uint64_t i = 0; i < e.count; ++i)
    for (const auto& p : e.properties)
      storeScalar(p.type, cur.value(p.type, "vertex " + std::to_string(i)),
                  records.data() + i * e.recordBytes + p.offset);
  resizeCloudFor(map, e.count, cloud);
  fillCloud(map, records.data(), 0, e.count, cloud, 0);
}

// Walks an element record by record; face index lists go to `faces` when given.
void walkElement(const std::string& file, const PlyElement& e, DataCursor& cur, Faces* faces) {
  if (!cur.ascii() && !e.hasLists) {
    cur.take(e.count * e.recordBytes, "element " + e.name);
    return;
  }
  const bool isFace = faces && (e.name == "face");
  std::size_t minRecord = 0;
  for (const auto& p : e.properties)
    minRecord += p.isList ? scalarSize(p.countType) : scalarSize(p.type);
  if (e.count * (cur.ascii() ? 1 : minRecord) > cur.remaining())
    throw FormatError(file, "element " + e.name + " claims " + std::to_string(e.count) +
                                " records but only " + std::to_string(cur.remaining()) +
                                " bytes remain (truncated file or lying header)");
  if (isFace) faces->reserve(faces->size() + e.count);
  std::vector<std::int64_t> poly;
  for (std::uint64_t i = 0; i < e.count; ++i) {
    for (const auto& p : e.properties) {
      const bool indices =
          isFace && p.isList && (p.name == "vertex_indices" || p.name == "vertex_index");
      if (!p.isList) {
        if (cur.ascii())
          cur.value(p.type, e.name + " " + std::to_string(i));
        else
          cur.take(scalarSize(p.type), e.name + " " + std::to_string(i));
        continue;
      }
      const double n = cur.value(p.countType, e.name + " " + std::to_string(i) + " list count");
      if (n < 0)
        throw FormatError(file, e.name + " " + std::to_string(i) + " has a negative list count");
      const auto count = static_cast<std::size_t>(n);
      if (!indices) {
        if (cur.ascii())
          for (std::size_t k = 0; k < count; ++k) cur.value(p.type, e.name + " list");
        else
          cur.take(count * scalarSize(p.type), e.name + " " + std::to_string(i) + " list");
        continue;
      }
      poly.resize(count);
      if (!cur.ascii() && !cur.swap() && (p.type == ScalarType::I32 || p.type == ScalarType::U32)) {
        const std::uint8_t* q = cur.take(4 * count, "face " + std::to_string(i));
        for (std::size_t k = 0; k < count; ++k) {
          std::uint32_t u;
          std::memcpy(&u, q + 4 * k, 4);
          poly[k] = p.type == ScalarType::I32 ? std::int64_t(std::int32_t(u)) : std::int64_t(u);
        }
      } else {
        for (std::size_t k = 0; k < count; ++k)
          poly[k] = static_cast<std::int64_t>(cur.value(p.type, "face " + std::to_string(i)));
      }
      for (std::size_t k = 0; k < count; ++k)
        if (poly[k] < 0 || poly[k] > 0xffffffffLL)
          throw FormatError(
              file, "face " + std::to_string(i) + " has vertex index " + std::to_string(poly[k]));
      for (std::size_t k = 1; k + 1 < count; ++k)  // triangle fan
        faces->push_back(
            {std::uint32_t(poly[0]), std::uint32_t(poly[k]), std::uint32_t(poly[k + 1])});
    }
  }
}

}  // namespace

PointCloud decodePly(const std::string& name, const std::uint8_t* data, std::size_t size,
                     Faces* faces) {
  const PlyHeader h =
      parsePlyHeader(name, std::string_view(reinterpret_cast<const char*>(data), size));
  DataCursor cur(name, h, data + h.dataOffset, size - h.dataOffset);
  PointCloud cloud;
  bool haveVertices = false;
  for (const auto& e : h.elements) {
    if (e.name == "vertex" && !haveVertices) {
      readVertices(name, h, e, cur, cloud);
      haveVertices = true;
    } else if (faces || e.name != "face") {
      walkElement(name, e, cur, faces);
    } else {
      break;  // nothing after the faces is needed for a cloud
    }
    if (haveVertices && !faces) break;
  }
  if (!haveVertices) throw FormatError(name, "PLY has no vertex element");
  if (faces) {
    for (std::size_t i = 0; i < faces->size(); ++i)
      for (std::uint32_t v : (*faces)[i])
        if (v >= cloud.size())
          throw FormatError(name, "triangle " + std::to_string(i) + " uses vertex " +
                                      std::to_string(v) + " but there are only " +
                                      std::to_string(cloud.size()) + " vertices");
  }
  return cloud;
}

PointCloud readPlyCloud(const std::filesystem::path& path) {
  return withFileBytes(path, [&](const std::uint8_t* data, std::size_t size) {
    return decodePly(path.string(), data, size, nullptr);
  });
}

TriangleMesh readPlyMesh(const std::filesystem::path& path) {
  TriangleMesh mesh;
  PointCloud cloud = withFileBytes(path, [&](const std::uint8_t* data, std::size_t size) {
    return decodePly(path.string(), data, size, &mesh.faces);
  });
  mesh.vertices = std::move(cloud.xyz);
  mesh.colors = std::move(cloud.rgb);
  return mesh;
}

}  // namespace s4d
