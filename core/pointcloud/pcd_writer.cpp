#include "core/pointcloud/pcd.h"

#include <cstring>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/pointcloud/lzf.h"
#include "core/pointcloud/pcd_ascii.h"

namespace s4d {
namespace {

void checkChannels(const PointCloud& c) {
  const std::size_t n = c.size();
  auto ok = [n](std::size_t s) { return s == 0 || s == n; };
  if (!ok(c.intensity.size()) || !ok(c.ring.size()) || !ok(c.time.size()) || !ok(c.rgb.size()))
    throw InvalidArgument("writePcd: a channel's length differs from the number of points");
}

PcdHeader layoutFor(const PointCloud& c, const PcdWriteOptions& o) {
  PcdHeader h;
  h.encoding = o.encoding;
  auto add = [&h](const char* name, ScalarType type) {
    h.fields.push_back(PcdField{name, type, 1, h.pointBytes});
    h.pointBytes += scalarSize(type);
  };
  add("x", ScalarType::F32);
  add("y", ScalarType::F32);
  add("z", ScalarType::F32);
  if (c.hasIntensity()) add("intensity", ScalarType::F32);
  if (c.hasRing()) add("ring", ScalarType::U16);
  if (c.hasTime()) add("timestamp", ScalarType::F64);
  if (c.hasRgb()) add("rgb", o.encoding == PcdEncoding::Ascii ? ScalarType::U32 : ScalarType::F32);
  h.points = c.size();
  if (o.width == 0 && o.height == 0) {
    h.width = h.points;
    h.height = 1;
  } else {
    if (std::uint64_t(o.width) * o.height != h.points)
      throw InvalidArgument("writePcd: width x height = " + std::to_string(o.width) + " x " +
                            std::to_string(o.height) + " does not match " +
                            std::to_string(h.points) + " points");
    h.width = o.width;
    h.height = o.height;
  }
  return h;
}

// Point-major records in the header's field order.
std::vector<std::uint8_t> packRecords(const PointCloud& c, const PcdHeader& h) {
  std::vector<std::uint8_t> out(h.points * h.pointBytes);
  std::uint8_t* p = out.data();
  for (std::size_t i = 0; i < c.size(); ++i, p += h.pointBytes) {
    std::uint8_t* q = p;
    auto put = [&q](const void* v, std::size_t n) {
      std::memcpy(q, v, n);
      q += n;
    };
    put(c.xyz[i].data(), 12);
    if (c.hasIntensity()) put(&c.intensity[i], 4);
    if (c.hasRing()) put(&c.ring[i], 2);
    if (c.hasTime()) put(&c.time[i], 8);
    if (c.hasRgb()) put(&c.rgb[i], 4);
  }
  return out;
}

// binary_compressed stores each field's values for all points one after another.
std::vector<std::uint8_t> fieldMajor(const std::vector<std::uint8_t>& records, const PcdHeader& h) {
  std::vector<std::uint8_t> out(records.size());
  // An empty cloud has no records, and offsetting their null data() would be undefined.
  if (h.points == 0) return out;
  std::uint8_t* dst = out.data();
  for (const auto& f : h.fields) {
    const std::size_t b = f.bytes();
    const std::uint8_t* src = records.data() + f.offset;
    for (std::uint64_t i = 0; i < h.points; ++i, dst += b, src += h.pointBytes)
      std::memcpy(dst, src, b);
  }
  return out;
}

std::string headerText(const PcdHeader& h) {
  std::string s = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
  for (const auto& f : h.fields) s += " " + f.name;
  s += "\nSIZE";
  for (const auto& f : h.fields) s += " " + std::to_string(scalarSize(f.type));
  s += "\nTYPE";
  for (const auto& f : h.fields) s += std::string(" ") + pcdTypeLetter(f.type);
  s += "\nCOUNT";
  for (const auto& f : h.fields) s += " " + std::to_string(f.count);
  s += "\nWIDTH " + std::to_string(h.width) + "\nHEIGHT " + std::to_string(h.height) +
       "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(h.points) + "\nDATA " +
       pcdEncodingName(h.encoding) + "\n";
  return s;
}

}  // namespace

std::string encodePcd(const PointCloud& cloud, const PcdWriteOptions& options) {
  checkChannels(cloud);
  const PcdHeader h = layoutFor(cloud, options);
  const std::vector<std::uint8_t> records = packRecords(cloud, h);
  std::string out = headerText(h);
  switch (options.encoding) {
    case PcdEncoding::Binary:
      out.append(reinterpret_cast<const char*>(records.data()), records.size());
      break;
    case PcdEncoding::BinaryCompressed: {
      const std::vector<std::uint8_t> raw = fieldMajor(records, h);
      if (raw.size() > 0xffffffffu)
        throw InvalidArgument("writePcd: binary_compressed holds at most 4 GiB of point data");
      const std::vector<std::uint8_t> packed = lzfCompress(raw.data(), raw.size());
      const std::uint32_t sizes[2] = {static_cast<std::uint32_t>(packed.size()),
                                      static_cast<std::uint32_t>(raw.size())};
      out.append(reinterpret_cast<const char*>(sizes), 8);
      out.append(reinterpret_cast<const char*>(packed.data()), packed.size());
      break;
    }
    case PcdEncoding::Ascii:
      out.reserve(out.size() + records.size() * 3);
      appendPcdAsciiRows(h, records.data(), out);
      break;
  }
  return out;
}

void writePcd(const std::filesystem::path& path, const PointCloud& cloud,
              const PcdWriteOptions& options) {
  writeFileAtomic(path, encodePcd(cloud, options));
}

}  // namespace s4d
