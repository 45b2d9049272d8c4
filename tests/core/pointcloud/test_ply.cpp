// PLY reader/writer: the real CloudCompare and Open3D files, round trips, bad input.
#include <gtest/gtest.h>

#include <cstring>
#include <sstream>

#include "core/pointcloud/pcd.h"
#include "core/pointcloud/ply.h"
#include "pointcloud_test_util.h"
#include "test_support.h"

namespace s4d {
namespace {
using test::expectFormatError;
using test::lidarData;
namespace fs = std::filesystem;

fs::path smplSample() {
  return fs::path(S4D_TESTDATA_DIR) / "smpl/sloper4d_smpl_sample.ply";
}

TEST(Ply, SmallGicpScansEqualTheFastGicpPcds) {
  const std::pair<const char*, const char*> pairs[] = {
      {"scan_pair_small_gicp_ply/source.ply", "scan_pair_fast_gicp/251371071.pcd"},
      {"scan_pair_small_gicp_ply/target.ply", "scan_pair_fast_gicp/251370668.pcd"}};
  for (const auto& [ply, pcd] : pairs) {
    SCOPED_TRACE(ply);
    const PointCloud a = readPlyCloud(lidarData(ply));
    const PointCloud b = readPcd(lidarData(pcd)).cloud;
    ASSERT_TRUE(a.hasIntensity());  // scalar_intensity
    test::expectCloudsEqual(a, b);
  }
}

TEST(Ply, SmplSampleMeshMatchesNumpy) {
  const TriangleMesh mesh = readPlyMesh(smplSample());
  ASSERT_EQ(mesh.vertices.size(), 6890u);
  ASSERT_EQ(mesh.faces.size(), 13776u);
  EXPECT_TRUE(mesh.indicesValid());
  ASSERT_EQ(mesh.colors.size(), 6890u);
  // Independent numpy parse of the binary layout (double xyz, uchar rgb; uchar + 3 uint).
  const auto r = test::runPython(R"(
import numpy as np
raw = open(')" + smplSample().string() +
                                 R"(', 'rb').read()
off = raw.index(b'end_header\n') + len(b'end_header\n')
v = np.frombuffer(raw, dtype=[('p', '<f8', 3), ('c', 'u1', 3)], count=6890, offset=off)
f = np.frombuffer(raw, dtype=[('n', 'u1'), ('i', '<u4', 3)], count=13776, offset=off + 6890 * 27)
assert (f['n'] == 3).all()
p = v['p'].astype(np.float32).astype(np.float64)
print(repr(p[:, 0].sum()), repr(p[:, 2].sum()), int(f['i'].sum()), int(f['i'][-1, 2]),
      int(v['c'][:, 0].astype(np.int64).sum()), int(v['c'][0, 0]) * 65536 + int(v['c'][0, 1]) * 256 + int(v['c'][0, 2]))
)");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  std::istringstream s(r.output);
  double sx, sz;
  std::uint64_t sumIdx, lastIdx, sumRed, rgb0;
  s >> sx >> sz >> sumIdx >> lastIdx >> sumRed >> rgb0;
  double mx = 0, mz = 0;
  std::uint64_t mIdx = 0, mRed = 0;
  for (const auto& v : mesh.vertices) mx += v.x(), mz += v.z();
  for (const auto& f : mesh.faces) mIdx += std::uint64_t(f[0]) + f[1] + f[2];
  for (auto c : mesh.colors) mRed += c >> 16;
  EXPECT_NEAR(mx, sx, 1e-9 * std::max(1.0, std::abs(sx)));
  EXPECT_NEAR(mz, sz, 1e-9 * std::max(1.0, std::abs(sz)));
  EXPECT_EQ(mIdx, sumIdx);
  EXPECT_EQ(mesh.faces.back()[2], lastIdx);
  EXPECT_EQ(mRed, sumRed);
  EXPECT_EQ(mesh.colors[0], rgb0);
}

class PlyRoundTrip : public ::testing::TestWithParam<PlyEncoding> {};

TEST_P(PlyRoundTrip, CloudChannelsSurvive) {
  test::TempDir dir("ply");
  const PointCloud cloud = test::makeFullCloud(2000);
  writePly(dir / "c.ply", cloud, GetParam());
  const PointCloud back = readPlyCloud(dir / "c.ply");
  test::expectCloudsEqual(cloud, back);
  EXPECT_EQ(parsePlyHeader("x", test::readBytes(dir / "c.ply")).encoding, GetParam());
}

TEST_P(PlyRoundTrip, MeshSurvives) {
  test::TempDir dir("ply");
  const TriangleMesh mesh = readPlyMesh(smplSample());
  writePly(dir / "m.ply", mesh, GetParam());
  const TriangleMesh back = readPlyMesh(dir / "m.ply");
  ASSERT_EQ(back.vertices.size(), mesh.vertices.size());
  EXPECT_EQ(back.vertices, mesh.vertices);
  EXPECT_EQ(back.faces, mesh.faces);
  EXPECT_EQ(back.colors, mesh.colors);
}

INSTANTIATE_TEST_SUITE_P(Encodings, PlyRoundTrip,
                         ::testing::Values(PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian,
                                           PlyEncoding::BinaryBigEndian),
                         [](const auto& info) { return std::string(plyEncodingName(info.param)); });

TEST(Ply, AsciiQuadsBecomeTriangleFansAndOtherElementsAreSkipped) {
  test::TempDir dir("ply");
  const fs::path file = dir / "q.ply";
  test::writeBytes(file,
                   "ply\r\nformat ascii 1.0\r\ncomment hand made\r\nelement vertex 4\r\n"
                   "property double x\r\nproperty double y\r\nproperty double z\r\n"
                   "property float nx\r\nelement face 1\r\nproperty uchar flags\r\n"
                   "property list uchar int vertex_indices\r\nelement edge 1\r\n"
                   "property int vertex1\r\nproperty int vertex2\r\nend_header\r\n"
                   "0 0 0 1\r\n1 0 0 1\r\n1 1 0 1\r\n0 1 0.5 1\r\n7 4 0 1 2 3\r\n0 1\r\n");
  const TriangleMesh m = readPlyMesh(file);
  ASSERT_EQ(m.faces.size(), 2u);
  EXPECT_EQ(m.faces[1], (std::array<std::uint32_t, 3>{0, 2, 3}));
  EXPECT_EQ(m.vertices[3], Eigen::Vector3f(0, 1, 0.5f));
  EXPECT_FALSE(m.hasColors());
}

std::string triHeader(const std::string& format, int vertices, int faces) {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
         std::to_string(faces) + "\nproperty list uchar int vertex_indices\nend_header\n";
}

TEST(PlyBadInput, TruncatedLyingAndOutOfRange) {
  test::TempDir dir("ply");
  const fs::path file = dir / "bad.ply";
  const std::string full = test::readBytes(smplSample());
  test::writeBytes(file, full.substr(0, full.size() / 3));
  expectFormatError([&] { readPlyMesh(file); }, file, "truncated");
  test::writeBytes(file, full.substr(0, full.size() - 5));
  expectFormatError([&] { readPlyMesh(file); }, file, "truncated");
  // The vertex block alone is intact, so the cloud still reads.
  EXPECT_EQ(readPlyCloud(file).size(), 6890u);
  test::writeBytes(file, triHeader("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  expectFormatError([&] { readPlyMesh(file); }, file, "uses vertex 3 but there are only 3");
  test::writeBytes(file, triHeader("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n");
  expectFormatError([&] { readPlyMesh(file); }, file, "vertex index -1");
  test::writeBytes(file, triHeader("ascii", 3, 1) + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n");
  expectFormatError([&] { readPlyMesh(file); }, file, "'zero' is not a number");
  test::writeBytes(file, triHeader("binary_little_endian", 300000000, 0) + "abc");
  expectFormatError([&] { readPlyCloud(file); }, file, "remain");
  test::writeBytes(file, triHeader("binary_little_endian", 3, 400000000) + std::string(36, '\0'));
  expectFormatError([&] { readPlyMesh(file); }, file, "claims 400000000 records");
  test::writeBytes(file, triHeader("binary_little_endian", 3, 1) + std::string(36, '\0') + "\x03");
  expectFormatError([&] { readPlyMesh(file); }, file, "truncated");
}

TEST(PlyBadInput, GarbageEmptyAndBadHeaders) {
  test::TempDir dir("ply");
  const fs::path file = dir / "bad.ply";
  test::writeBytes(file, "");
  expectFormatError([&] { readPlyCloud(file); }, file, "empty file");
  test::writeBytes(file, std::string(1000, 'Z'));
  expectFormatError([&] { readPlyCloud(file); }, file, "not a PLY file");
  test::writeBytes(file, "ply\nformat binary_middle_endian 1.0\nend_header\n");
  expectFormatError([&] { readPlyCloud(file); }, file, "unknown format");
  test::writeBytes(file,
                   "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n");
  expectFormatError([&] { readPlyCloud(file); }, file, "unknown property type 'float128'");
  test::writeBytes(file, "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n");
  expectFormatError([&] { readPlyCloud(file); }, file, "no end_header");
  test::writeBytes(file,
                   "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n");
  expectFormatError([&] { readPlyCloud(file); }, file, "no x, y and z");
  test::writeBytes(file, "ply\nformat ascii 1.0\nelement vertex 9999999999\nend_header\n");
  expectFormatError([&] { readPlyCloud(file); }, file, "exceeds the limit");
}

}  // namespace
}  // namespace s4d
