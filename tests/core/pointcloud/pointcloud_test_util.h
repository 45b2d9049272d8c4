#pragma once
// Helpers shared by the pointcloud tests.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "core/base/error.h"
#include "core/model/point_cloud.h"

namespace s4d::test {

inline std::filesystem::path lidarData(const std::string& rel) {
  return std::filesystem::path(S4D_TESTDATA_DIR) / "lidar" / rel;
}

inline void writeBytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline std::string readBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Asserts that fn throws FormatError whose message names `file` and contains `needle`.
inline void expectFormatError(const std::function<void()>& fn, const std::filesystem::path& file,
                              const std::string& needle) {
  try {
    fn();
    ADD_FAILURE() << "no FormatError for " << file << " (expected '" << needle << "')";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.file(), file.string()) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message '" << e.what() << "' lacks '" << needle << "'";
  }
}

// A cloud with every channel, deterministic values (including awkward ones).
inline PointCloud makeFullCloud(std::size_t n) {
  PointCloud c;
  for (std::size_t i = 0; i < n; ++i) {
    const float f = static_cast<float>(i);
    c.xyz.emplace_back(f * 0.37f - 11.f, 1e-3f * f, -2.5e4f + f);
    c.intensity.push_back(static_cast<float>(i % 256) + 0.25f);
    c.ring.push_back(static_cast<std::uint16_t>(i % 128));
    c.time.push_back(1634710215.123456789 + 1e-6 * static_cast<double>(i));
    c.rgb.push_back(static_cast<std::uint32_t>((i * 2654435761u) & 0xffffffu));
  }
  if (n > 2) c.rgb[1] = 0x000001;  // a subnormal when seen as a float
  return c;
}

inline void expectCloudsEqual(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.intensity.size(), b.intensity.size());
  ASSERT_EQ(a.ring.size(), b.ring.size());
  ASSERT_EQ(a.time.size(), b.time.size());
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const float u = a.xyz[i][k], v = b.xyz[i][k];
      if (std::isnan(u)) {
        ASSERT_TRUE(std::isnan(v)) << i;
      } else {
        ASSERT_EQ(u, v) << "point " << i << " axis " << k;
      }
    }
    if (a.hasIntensity()) ASSERT_EQ(a.intensity[i], b.intensity[i]) << i;
    if (a.hasRing()) ASSERT_EQ(a.ring[i], b.ring[i]) << i;
    if (a.hasTime()) ASSERT_EQ(a.time[i], b.time[i]) << i;
    if (a.hasRgb()) ASSERT_EQ(a.rgb[i], b.rgb[i]) << i;
  }
}

}  // namespace s4d::test
