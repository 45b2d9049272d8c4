#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/pointcloud/ply.h"

namespace s4d {
namespace {

// Appends values in the file's encoding: text tokens or (byte-swapped) binary.
class PlyOut {
 public:
  PlyOut(PlyEncoding e, std::string& out)
      : ascii_(e == PlyEncoding::Ascii),
        swap_(!ascii_ && ((e == PlyEncoding::BinaryBigEndian) ==
                          (std::endian::native == std::endian::little))),
        out_(out) {}

  template <typename T>
  void put(T v) {
    if (ascii_) {
      if (!first_) out_.push_back(' ');
      first_ = false;
      if constexpr (std::is_floating_point_v<T>) {
        if (std::isnan(v)) return out_.append("nan"), void();
      }
      char buf[40];
      const auto r = std::to_chars(buf, buf + sizeof(buf), +v);
      out_.append(buf, r.ptr);
      return;
    }
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (swap_)
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    out_.append(b, sizeof(T));
  }
  void endRecord() {
    if (ascii_) out_.push_back('\n');
    first_ = true;
  }

 private:
  bool ascii_;
  bool swap_;
  bool first_ = true;
  std::string& out_;
};

std::string headerStart(PlyEncoding e) {
  return std::string("ply\nformat ") + plyEncodingName(e) +
         " 1.0\ncomment written by SLOPER4D Studio\n";
}

void putRgb(PlyOut& o, std::uint32_t rgb) {
  o.put(std::uint8_t((rgb >> 16) & 0xff));
  o.put(std::uint8_t((rgb >> 8) & 0xff));
  o.put(std::uint8_t(rgb & 0xff));
}

}  // namespace

void writePly(const std::filesystem::path& path, const PointCloud& c, PlyEncoding encoding) {
  const std::size_t n = c.size();
  auto ok = [n](std::size_t s) { return s == 0 || s == n; };
  if (!ok(c.intensity.size()) || !ok(c.ring.size()) || !ok(c.time.size()) || !ok(c.rgb.size()))
    throw InvalidArgument("writePly: a channel's length differs from the number of points");
  std::string s = headerStart(encoding) + "element vertex " + std::to_string(n) +
                  "\nproperty float x\nproperty float y\nproperty float z\n";
  if (c.hasIntensity()) s += "property float intensity\n";
  if (c.hasRing()) s += "property ushort ring\n";
  if (c.hasTime()) s += "property double time\n";
  if (c.hasRgb()) s += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  s += "end_header\n";
  s.reserve(s.size() + n * (12 + (c.hasIntensity() ? 4 : 0) + (c.hasRing() ? 2 : 0) +
                            (c.hasTime() ? 8 : 0) + (c.hasRgb() ? 3 : 0)));
  PlyOut o(encoding, s);
  for (std::size_t i = 0; i < n; ++i) {
    o.put(c.xyz[i].x());
    o.put(c.xyz[i].y());
    o.put(c.xyz[i].z());
    if (c.hasIntensity()) o.put(c.intensity[i]);
    if (c.hasRing()) o.put(c.ring[i]);
    if (c.hasTime()) o.put(c.time[i]);
    if (c.hasRgb()) putRgb(o, c.rgb[i]);
    o.endRecord();
  }
  writeFileAtomic(path, s);
}

void writePly(const std::filesystem::path& path, const TriangleMesh& m, PlyEncoding encoding) {
  if (m.hasColors() && m.colors.size() != m.vertices.size())
    throw InvalidArgument("writePly: mesh has " + std::to_string(m.colors.size()) +
                          " colours for " + std::to_string(m.vertices.size()) + " vertices");
  if (!m.indicesValid()) throw InvalidArgument("writePly: a face index is out of range");
  std::string s = headerStart(encoding) + "element vertex " + std::to_string(m.vertices.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\n";
  if (m.hasColors()) s += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  s += "element face " + std::to_string(m.faces.size()) +
       "\nproperty list uchar uint vertex_indices\nend_header\n";
  PlyOut o(encoding, s);
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    o.put(m.vertices[i].x());
    o.put(m.vertices[i].y());
    o.put(m.vertices[i].z());
    if (m.hasColors()) putRgb(o, m.colors[i]);
    o.endRecord();
  }
  for (const auto& f : m.faces) {
    o.put(std::uint8_t(3));
    for (std::uint32_t v : f) o.put(v);
    o.endRecord();
  }
  writeFileAtomic(path, s);
}

}  // namespace s4d
