#include "core/pointcloud/channel_map.h"

#include <algorithm>
#include <cmath>

namespace s4d {
namespace {

template <typename Out>
void fillOne(const ChannelSource& src, const ChannelMap& map, const std::uint8_t* base,
             std::size_t first, std::size_t n, Out* out, std::size_t outStride,
             double scale = 1.0) {
  const std::uint8_t* in = base + src.offset + first * src.stride;
  convertStrided(src.type, in, src.stride, n, out, outStride, map.swapBytes, scale);
}

template <typename T>
void compact(std::vector<T>& v, const std::vector<std::uint8_t>& keep, std::size_t kept) {
  if (v.empty()) return;
  std::size_t w = 0;
  for (std::size_t i = 0; i < keep.size(); ++i)
    if (keep[i]) v[w++] = v[i];
  v.resize(kept);
}

}  // namespace

void resizeCloudFor(const ChannelMap& map, std::size_t n, PointCloud& cloud) {
  cloud.xyz.resize(n);
  cloud.intensity.resize(map.intensity.present ? n : 0);
  cloud.ring.resize(map.ring.present ? n : 0);
  cloud.time.resize(map.time.present ? n : 0);
  cloud.rgb.resize(map.hasColour() ? n : 0);
}

void fillCloud(const ChannelMap& map, const std::uint8_t* base, std::size_t first, std::size_t n,
               PointCloud& cloud, std::size_t outOffset) {
  if (n == 0) return;
  float* xyz = cloud.xyz[outOffset].data();
  fillOne(map.x, map, base, first, n, xyz + 0, 3);
  fillOne(map.y, map, base, first, n, xyz + 1, 3);
  fillOne(map.z, map, base, first, n, xyz + 2, 3);
  if (map.intensity.present)
    fillOne(map.intensity, map, base, first, n, cloud.intensity.data() + outOffset, 1);
  if (map.ring.present) fillOne(map.ring, map, base, first, n, cloud.ring.data() + outOffset, 1);
  if (map.time.present)
    fillOne(map.time, map, base, first, n, cloud.time.data() + outOffset, 1, map.timeScale);
  std::uint32_t* rgb = map.hasColour() ? cloud.rgb.data() + outOffset : nullptr;
  if (map.rgbPacked.present) {
    const ChannelSource& s = map.rgbPacked;
    copyWords32(base + s.offset + first * s.stride, s.stride, n, rgb, map.swapBytes);
    for (std::size_t i = 0; i < n; ++i) rgb[i] &= 0x00ffffffu;  // drop alpha
  } else if (rgb) {
    // Components are 8-bit in practice; wider types are clamped to 0..255.
    auto component = [&](const ChannelSource& s, int shift) {
      const std::uint8_t* in = base + s.offset + first * s.stride;
      for (std::size_t i = 0; i < n; ++i, in += s.stride) {
        double v = 0;
        convertStrided(s.type, in, s.stride, 1, &v, 1, map.swapBytes);
        if (s.type == ScalarType::F32 || s.type == ScalarType::F64) v *= 255.0;  // 0..1 floats
        const auto c = static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0, 255.0)));
        rgb[i] |= c << shift;
      }
    };
    for (std::size_t i = 0; i < n; ++i) rgb[i] = 0;
    if (map.red.type == ScalarType::U8 && map.green.type == ScalarType::U8 &&
        map.blue.type == ScalarType::U8) {
      const std::uint8_t* r = base + map.red.offset + first * map.red.stride;
      const std::uint8_t* g = base + map.green.offset + first * map.green.stride;
      const std::uint8_t* b = base + map.blue.offset + first * map.blue.stride;
      for (std::size_t i = 0; i < n; ++i)
        rgb[i] = (std::uint32_t(r[i * map.red.stride]) << 16) |
                 (std::uint32_t(g[i * map.green.stride]) << 8) | b[i * map.blue.stride];
    } else {
      component(map.red, 16);
      component(map.green, 8);
      component(map.blue, 0);
    }
  }
}

std::size_t dropNonFinitePoints(PointCloud& cloud) {
  const std::size_t n = cloud.xyz.size();
  std::vector<std::uint8_t> keep(n);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = cloud.xyz[i];
    keep[i] = std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
    kept += keep[i];
  }
  if (kept == n) return 0;
  compact(cloud.xyz, keep, kept);
  compact(cloud.intensity, keep, kept);
  compact(cloud.ring, keep, kept);
  compact(cloud.time, keep, kept);
  compact(cloud.rgb, keep, kept);
  return n - kept;
}

}  // namespace s4d
