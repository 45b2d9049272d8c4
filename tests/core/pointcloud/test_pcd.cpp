// PCD reader/writer: real files cross-checked with an independent numpy reader, round trips
// of every DATA variant, and bad input.
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <sstream>

#include "core/pointcloud/pcd.h"
#include "pointcloud_test_util.h"
#include "test_support.h"

namespace s4d {
namespace {
using test::expectFormatError;
using test::lidarData;
namespace fs = std::filesystem;

struct Reference {
  std::size_t points = 0, finite = 0;
  double sum[3] = {0, 0, 0};
  std::string intensity, ringMax, tMin, tMax, rgbXor;
};

std::map<std::string, Reference> runReference(const std::vector<fs::path>& files) {
  std::string cmd = "/usr/bin/python3 " S4D_SOURCE_DIR "/tests/core/pointcloud/pcd_reference.py";
  for (const auto& f : files) cmd += " " + f.string();
  const auto r = test::runCommand(cmd);
  EXPECT_EQ(r.exitCode, 0) << r.output;
  std::map<std::string, Reference> out;
  std::istringstream lines(r.output);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream s(line);
    std::string path;
    Reference ref;
    s >> path >> ref.points >> ref.finite >> ref.sum[0] >> ref.sum[1] >> ref.sum[2] >>
        ref.intensity >> ref.ringMax >> ref.tMin >> ref.tMax >> ref.rgbXor;
    out[path] = ref;
  }
  return out;
}

std::vector<fs::path> allTestPcds() {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(lidarData("")))
    if (e.path().extension() == ".pcd") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(Pcd, EveryTestdataFileMatchesIndependentNumpyReader) {
  const auto files = allTestPcds();
  ASSERT_GE(files.size(), 13u);
  const auto refs = runReference(files);
  ASSERT_EQ(refs.size(), files.size());
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const Reference& ref = refs.at(file.string());
    const PcdReadResult r = readPcd(file);
    EXPECT_EQ(r.header.points, ref.points);
    EXPECT_EQ(r.cloud.size(), ref.finite);
    EXPECT_EQ(r.droppedNaN, ref.points - ref.finite);
    double sum[3] = {0, 0, 0}, si = 0, tmin = 1e300, tmax = -1e300;
    std::uint32_t rgbXor = 0;
    unsigned ringMax = 0;
    for (std::size_t i = 0; i < r.cloud.size(); ++i) {
      for (int k = 0; k < 3; ++k) sum[k] += r.cloud.xyz[i][k];
      if (r.cloud.hasIntensity()) si += r.cloud.intensity[i];
      if (r.cloud.hasRing()) ringMax = std::max<unsigned>(ringMax, r.cloud.ring[i]);
      if (r.cloud.hasTime())
        tmin = std::min(tmin, r.cloud.time[i]), tmax = std::max(tmax, r.cloud.time[i]);
      if (r.cloud.hasRgb()) rgbXor ^= r.cloud.rgb[i];
    }
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(sum[k], ref.sum[k], 1e-6 * std::max(1.0, std::abs(ref.sum[k])));
    EXPECT_EQ(r.cloud.hasIntensity(), ref.intensity != "-");
    if (ref.intensity != "-") EXPECT_NEAR(si, std::stod(ref.intensity), 1e-6 * std::max(1.0, si));
    EXPECT_EQ(r.cloud.hasRing(), ref.ringMax != "-");
    if (ref.ringMax != "-") EXPECT_EQ(ringMax, std::stoul(ref.ringMax));
    EXPECT_EQ(r.cloud.hasTime(), ref.tMin != "-");
    if (ref.tMin != "-") {
      EXPECT_DOUBLE_EQ(tmin, std::stod(ref.tMin));
      EXPECT_DOUBLE_EQ(tmax, std::stod(ref.tMax));
    }
    EXPECT_EQ(r.cloud.hasRgb(), ref.rgbXor != "-");
    if (ref.rgbXor != "-") EXPECT_EQ(rgbXor, std::stoul(ref.rgbXor));
  }
}

TEST(Pcd, HesaiBinaryCompressedHasRingAndFloat64Timestamps) {
  const auto r = readPcd(lidarData("pjlab_top_center_seq5/2021-10-26-16-21-29-468.pcd"));
  EXPECT_EQ(r.header.encoding, PcdEncoding::BinaryCompressed);
  ASSERT_EQ(r.header.fields.size(), 6u);
  EXPECT_EQ(r.header.fields[5].name, "timestamp");
  EXPECT_EQ(r.header.fields[5].type, ScalarType::F64);
  EXPECT_EQ(r.header.pointBytes, 26u);
  ASSERT_EQ(r.cloud.size(), 80787u);
  ASSERT_TRUE(r.cloud.hasRing() && r.cloud.hasTime() && r.cloud.hasIntensity());
  // The sweep spans one 10 Hz revolution ending at the capture time in the file name
  // (16:21:29.468 local = 1635236489.468 UTC+8).
  const auto [lo, hi] = std::minmax_element(r.cloud.time.begin(), r.cloud.time.end());
  EXPECT_NEAR(*hi - *lo, 0.1, 0.002);
  EXPECT_NEAR(*hi, 1635236489.469, 0.002);
}

TEST(Pcd, AsciiFileFirstPointMatchesText) {
  const auto r = readPcd(lidarData("pjlab_lidar_camera_pair/0.pcd"));
  EXPECT_EQ(r.header.encoding, PcdEncoding::Ascii);
  ASSERT_EQ(r.cloud.size(), 78238u);
  // First data line of the file: "21.647913 0.19822195 -1.8524752 11".
  EXPECT_EQ(r.cloud.xyz[0].x(), 21.647913f);
  EXPECT_EQ(r.cloud.xyz[0].y(), 0.19822195f);
  EXPECT_EQ(r.cloud.xyz[0].z(), -1.8524752f);
  EXPECT_EQ(r.cloud.intensity[0], 11.f);
}

TEST(Pcd, BinaryFileFirstPointMatchesRawBytes) {
  const fs::path file = lidarData("pjlab_qt/qt.pcd");
  const auto r = readPcd(file);
  const std::string bytes = test::readBytes(file);
  const std::size_t data = bytes.find("DATA binary\n") + 12;
  float xyzi[4];
  double t;
  std::memcpy(xyzi, bytes.data() + data, 16);
  std::memcpy(&t, bytes.data() + data + 16, 8);
  EXPECT_EQ(r.cloud.xyz[0].x(), xyzi[0]);
  EXPECT_EQ(r.cloud.xyz[0].z(), xyzi[2]);
  EXPECT_EQ(r.cloud.intensity[0], xyzi[3]);
  EXPECT_EQ(r.cloud.time[0], t);
}

TEST(Pcd, OrganizedCloudWithNaNKeepsOrDropsHoles) {
  const fs::path file = lidarData("pcl_testdata/table_scene_mug_stereo_textured.pcd");
  const auto dropped = readPcd(file);
  EXPECT_TRUE(dropped.header.organized());
  EXPECT_EQ(dropped.header.width, 640u);
  EXPECT_EQ(dropped.header.height, 480u);
  EXPECT_EQ(dropped.cloud.size(), 209280u);
  EXPECT_EQ(dropped.droppedNaN, 307200u - 209280u);
  EXPECT_EQ(dropped.cloud.rgb.size(), dropped.cloud.size());

  const auto kept = readPcd(file, PcdReadOptions{.dropNaN = false});
  EXPECT_EQ(kept.cloud.size(), 307200u);
  EXPECT_EQ(kept.droppedNaN, 0u);
  std::size_t nan = 0;
  for (const auto& p : kept.cloud.xyz) nan += std::isnan(p.x());
  EXPECT_EQ(nan, 307200u - 209280u);
}

class PcdRoundTrip : public ::testing::TestWithParam<PcdEncoding> {};

TEST_P(PcdRoundTrip, AllChannelsSurviveExactly) {
  test::TempDir dir("pcd");
  PointCloud cloud = test::makeFullCloud(5000);
  cloud.xyz[7].x() = std::numeric_limits<float>::quiet_NaN();  // a hole, kept below
  const fs::path file = dir / "c.pcd";
  writePcd(file, cloud, PcdWriteOptions{.encoding = GetParam(), .width = 100, .height = 50});
  const auto r = readPcd(file, PcdReadOptions{.dropNaN = false});
  EXPECT_EQ(r.header.encoding, GetParam());
  EXPECT_EQ(r.header.width, 100u);
  EXPECT_EQ(r.header.height, 50u);
  test::expectCloudsEqual(cloud, r.cloud);
  // And dropping removes exactly the hole.
  EXPECT_EQ(readPcd(file).droppedNaN, 1u);
}

TEST_P(PcdRoundTrip, XyzOnlyAndEmptyClouds) {
  test::TempDir dir("pcd");
  PointCloud cloud;
  cloud.xyz = {{1, 2, 3}, {-4, 5.5f, 1e-30f}};
  writePcd(dir / "a.pcd", cloud, {.encoding = GetParam()});
  const auto r = readPcd(dir / "a.pcd");
  test::expectCloudsEqual(cloud, r.cloud);
  EXPECT_EQ(r.header.fields.size(), 3u);
  writePcd(dir / "e.pcd", PointCloud{}, {.encoding = GetParam()});
  EXPECT_EQ(readPcd(dir / "e.pcd").cloud.size(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Encodings, PcdRoundTrip,
                         ::testing::Values(PcdEncoding::Ascii, PcdEncoding::Binary,
                                           PcdEncoding::BinaryCompressed),
                         [](const auto& info) { return std::string(pcdEncodingName(info.param)); });

TEST(Pcd, WrittenCompressedFileDecodesWithNumpyReference) {
  test::TempDir dir("pcd");
  const PointCloud cloud = test::makeFullCloud(3000);
  const fs::path file = dir / "c.pcd";
  writePcd(file, cloud, {.encoding = PcdEncoding::BinaryCompressed});
  const auto refs = runReference({file});
  ASSERT_EQ(refs.count(file.string()), 1u);
  const Reference& ref = refs.at(file.string());
  EXPECT_EQ(ref.points, 3000u);
  double sx = 0;
  for (const auto& p : cloud.xyz) sx += p.x();
  EXPECT_NEAR(ref.sum[0], sx, 1e-6 * std::abs(sx));
  EXPECT_EQ(ref.ringMax, "127");
}

TEST(Pcd, WriterRejectsBadLayout) {
  PointCloud cloud = test::makeFullCloud(10);
  EXPECT_THROW(encodePcd(cloud, {.width = 3, .height = 3}), InvalidArgument);
  cloud.ring.pop_back();
  EXPECT_THROW(encodePcd(cloud), InvalidArgument);
}

// ---- bad input ----

std::string header(const std::string& fields, const std::string& size, const std::string& type,
                   const std::string& counts, std::uint64_t width, std::uint64_t height,
                   std::uint64_t points, const std::string& data) {
  return "VERSION 0.7\nFIELDS " + fields + "\nSIZE " + size + "\nTYPE " + type + "\nCOUNT " +
         counts + "\nWIDTH " + std::to_string(width) + "\nHEIGHT " + std::to_string(height) +
         "\nPOINTS " + std::to_string(points) + "\nDATA " + data + "\n";
}

TEST(PcdBadInput, TruncatedBinaryNamesExpectedAndActualBytes) {
  test::TempDir dir("pcd");
  const std::string full = test::readBytes(lidarData("scan_pair_fast_gicp/251370668.pcd"));
  const fs::path file = dir / "trunc.pcd";
  test::writeBytes(file, full.substr(0, full.size() - 100));
  const std::size_t dataBytes = 69088u * 16u;
  expectFormatError([&] { readPcd(file); }, file, std::to_string(dataBytes));
  expectFormatError([&] { readPcd(file); }, file, std::to_string(dataBytes - 100));
}

TEST(PcdBadInput, TruncatedCompressedAndCorruptLzf) {
  test::TempDir dir("pcd");
  const std::string full = test::readBytes(lidarData("pcl_testdata/milk.pcd"));
  const fs::path file = dir / "c.pcd";
  test::writeBytes(file, full.substr(0, full.size() / 2));
  expectFormatError([&] { readPcd(file); }, file, "truncated");
  std::string corrupt = full;
  const std::size_t data = corrupt.find("binary_compressed\n") + 18 + 8;
  for (std::size_t i = data + 100; i < corrupt.size(); i += 7) corrupt[i] = char(0xff);
  test::writeBytes(file, corrupt);
  expectFormatError([&] { readPcd(file); }, file, "corrupt");
}

TEST(PcdBadInput, LyingHeaders) {
  test::TempDir dir("pcd");
  const fs::path file = dir / "bad.pcd";
  const std::string body(16 * 10, '\0');
  // POINTS disagrees with WIDTH x HEIGHT.
  test::writeBytes(file, header("x y z", "4 4 4", "F F F", "1 1 1", 10, 1, 12, "binary") + body);
  expectFormatError([&] { readPcd(file); }, file, "POINTS 12 is not WIDTH 10 x HEIGHT 1");
  // SIZE does not fit TYPE.
  test::writeBytes(file, header("x y z", "4 4 3", "F F F", "1 1 1", 10, 1, 10, "binary") + body);
  expectFormatError([&] { readPcd(file); }, file, "'z' has TYPE F with SIZE 3");
  test::writeBytes(file, header("x y z", "4 4 4", "F F Q", "1 1 1", 10, 1, 10, "binary") + body);
  expectFormatError([&] { readPcd(file); }, file, "do not agree");
  // Field lists of different lengths.
  test::writeBytes(file, header("x y z", "4 4", "F F F", "1 1 1", 10, 1, 10, "binary") + body);
  expectFormatError([&] { readPcd(file); }, file, "SIZE lists 2 values for 3 FIELDS");
  // No xyz.
  test::writeBytes(file, header("a b c", "4 4 4", "F F F", "1 1 1", 10, 1, 10, "binary") + body);
  expectFormatError([&] { readPcd(file); }, file, "no x, y and z");
  // Packed colour that is not 4 bytes.
  test::writeBytes(
      file, header("x y z rgb", "4 4 4 2", "F F F U", "1 1 1 1", 10, 1, 10, "binary") + body);
  expectFormatError([&] { readPcd(file); }, file, "SIZE 4");
  // Compressed size header that disagrees with POINTS.
  std::string c = header("x y z", "4 4 4", "F F F", "1 1 1", 10, 1, 10, "binary_compressed");
  const std::uint32_t sizes[2] = {4, 99};
  c.append(reinterpret_cast<const char*>(sizes), 8).append("abcd");
  test::writeBytes(file, c);
  expectFormatError([&] { readPcd(file); }, file, "uncompressed size is 99");
}

TEST(PcdBadInput, BillionsOfPointsRefusedBeforeAllocating) {
  test::TempDir dir("pcd");
  const fs::path file = dir / "huge.pcd";
  test::writeBytes(
      file, header("x y z", "4 4 4", "F F F", "1 1 1", 400000000, 1, 400000000, "binary") + "xyz");
  expectFormatError([&] { readPcd(file); }, file, "needs 4800000000");
  test::writeBytes(file,
                   header("x y z", "4 4 4", "F F F", "1 1 1", 4000000000, 1, 4000000000, "binary"));
  expectFormatError([&] { readPcd(file); }, file, "exceeds the limit");
  test::writeBytes(
      file,
      header("x y z", "4 4 4", "F F F", "1 1 1", 100000, 100000, 10000000000, "ascii") + "1 2 3\n");
  expectFormatError([&] { readPcd(file); }, file, "POINTS");
  test::writeBytes(
      file,
      header("x y z", "4 4 4", "F F F", "1 1 1", 300000000, 1, 300000000, "ascii") + "1 2 3\n");
  expectFormatError([&] { readPcd(file); }, file, "too few for POINTS 300000000");
  std::string c =
      header("x y z", "4 4 4", "F F F", "1 1 1", 300000000, 1, 300000000, "binary_compressed");
  const std::uint32_t sizes[2] = {4, 3600000000u};
  c.append(reinterpret_cast<const char*>(sizes), 8).append("abcd");
  test::writeBytes(file, c);
  expectFormatError([&] { readPcd(file); }, file, "uncompressed size");
}

TEST(PcdBadInput, GarbageEmptyAndBadAscii) {
  test::TempDir dir("pcd");
  const fs::path file = dir / "g.pcd";
  test::writeBytes(file, "");
  expectFormatError([&] { readPcd(file); }, file, "empty file");
  std::string garbage(4096, '\0');
  for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = char((i * 7919) % 251);
  test::writeBytes(file, garbage);
  expectFormatError([&] { readPcd(file); }, file, "header line");
  test::writeBytes(file, "VERSION 0.7\nFIELDS x y z\n");
  expectFormatError([&] { readPcd(file); }, file, "no DATA line");
  const std::string h = header("x y z", "4 4 4", "F F F", "1 1 1", 3, 1, 3, "ascii");
  test::writeBytes(file, h + "1 2 3\n4 5\n7 8 9\n");
  expectFormatError([&] { readPcd(file); }, file, "has 2 values, expected 3");
  test::writeBytes(file, h + "1 2 3\n4 5 6\n");
  expectFormatError([&] { readPcd(file); }, file, "ascii data has 2 points but POINTS says 3");
  test::writeBytes(file, h + "1 2 3\n4 5 six\n7 8 9\n");
  expectFormatError([&] { readPcd(file); }, file, "'six' is not a number");
  test::writeBytes(file, "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH abc\n");
  expectFormatError([&] { readPcd(file); }, file, "'abc' is not a valid number");
  expectFormatError([&] { readPcd(dir / "missing.pcd"); }, dir / "missing.pcd", "cannot open");
  // An integer field holding a number no 64-bit integer holds (found by fuzz_pcd: the cast
  // was undefined behaviour) is refused, like any other bad value.
  const std::string hi = header("x y z ring", "4 4 4 2", "F F F U", "1 1 1 1", 1, 1, 1, "ascii");
  test::writeBytes(file, hi + "1 2 3 34444444444444444444444444\n");
  expectFormatError([&] { readPcd(file); }, file, "is not a number");
  const std::string hs = header("x y z label", "4 4 4 8", "F F F I", "1 1 1 1", 1, 1, 1, "ascii");
  test::writeBytes(file, hs + "1 2 3 -1e300\n");
  expectFormatError([&] { readPcd(file); }, file, "is not a number");
  test::writeBytes(file, hs + "1 2 3 -12.0\n");  // an integral value written as a float is fine
  EXPECT_EQ(readPcd(file).cloud.size(), 1u);
}

TEST(Pcd, Version06HeaderWithoutViewpointAndCount) {
  test::TempDir dir("pcd");
  const fs::path file = dir / "v06.pcd";
  test::writeBytes(file,
                   "# .PCD v.6\nVERSION .6\nFIELDS x y z intensity\nSIZE 4 4 4 2\nTYPE F F F U\n"
                   "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3 100\r\n\n4 5 6 65535\n");
  const auto r = readPcd(file);
  ASSERT_EQ(r.cloud.size(), 2u);
  EXPECT_EQ(r.cloud.xyz[1], Eigen::Vector3f(4, 5, 6));
  EXPECT_EQ(r.cloud.intensity[1], 65535.f);
}

TEST(Pcd, IntegerTimeIsNanosecondsAndExtraFieldsAreSkipped) {
  test::TempDir dir("pcd");
  const fs::path file = dir / "ouster.pcd";
  test::writeBytes(file, header("x y z _ t reflectivity ring", "4 4 4 1 4 2 1", "F F F U U U U",
                                "1 1 1 4 1 1 1", 2, 1, 2, "ascii") +
                             "1 2 3 0 0 0 0 50000000 7 3\n4 5 6 9 9 9 9 100000000 8 4\n");
  const auto r = readPcd(file);
  ASSERT_EQ(r.cloud.size(), 2u);
  EXPECT_DOUBLE_EQ(r.cloud.time[1], 0.1);
  EXPECT_EQ(r.cloud.ring[0], 3u);
  EXPECT_FALSE(r.cloud.hasIntensity());
}

}  // namespace
}  // namespace s4d
