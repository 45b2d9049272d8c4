// .npz: archives from np.savez / np.savez_compressed (also with zip64 records) read exactly;
// archives written here pass numpy and zipfile's CRC check; corrupt archives are refused.
#include <gtest/gtest.h>

#include <fstream>
#include <numeric>

#include "core/base/error.h"
#include "core/npz/npz.h"
#include "test_support.h"

using namespace s4d;

namespace {

std::string readBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
void writeBytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

const char* kNumpyArchives = R"(
import numpy as np, zipfile
d = '%DIR%'
big = np.arange(300000, dtype='<f8').reshape(1000, 300) * 0.25
arrays = dict(v_template=big, f=np.arange(12, dtype='<u4').reshape(4, 3),
              flags=np.array([True, False]), scalar=np.int16(-3),
              fortran=np.asfortranarray(np.arange(6, dtype='>i8').reshape(2, 3)),
              empty=np.zeros((0, 24)))
np.savez(d + '/plain.npz', **arrays)
np.savez_compressed(d + '/compressed.npz', **arrays)
zipfile.ZIP64_LIMIT = 16   # makes Python write zip64 central and end records
np.savez_compressed(d + '/zip64.npz', **arrays)
with zipfile.ZipFile(d + '/zip64.npz') as z:
    assert any(b'\x01\x00' in i.extra[:2] for i in z.infolist())
print('OK')
)";

void checkNumpyArchive(const std::filesystem::path& path) {
  SCOPED_TRACE(path.string());
  const NpzReader reader(path);
  auto names = reader.names();
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names,
            (std::vector<std::string>{"empty", "f", "flags", "fortran", "scalar", "v_template"}));
  const NpyArray big = reader.read("v_template");
  EXPECT_EQ(big.shapeString(), "(1000, 300)");
  const auto v = big.toDoubles();
  for (std::size_t i = 0; i < v.size(); i += 997) ASSERT_EQ(v[i], i * 0.25);
  EXPECT_EQ(v.back(), 299999 * 0.25);
  EXPECT_EQ(reader.read("f").toInt64s().at(11), 11);
  EXPECT_EQ(reader.read("flags").toDoubles(), (std::vector<double>{1, 0}));
  EXPECT_EQ(reader.read("scalar").toDoubles(), std::vector<double>{-3});
  EXPECT_EQ(reader.read("fortran").toInt64s(), (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(reader.read("empty").shapeString(), "(0, 24)");
}

}  // namespace

TEST(Npz, ReadsSavezSavezCompressedAndZip64ArchivesFromNumpy) {
  test::TempDir dir("npz");
  std::string script = kNumpyArchives;
  script.replace(script.find("%DIR%"), 5, dir.path().string());
  const auto r = test::runPython(script);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  checkNumpyArchive(dir / "plain.npz");
  checkNumpyArchive(dir / "compressed.npz");
  checkNumpyArchive(dir / "zip64.npz");
  EXPECT_EQ(NpzReader(dir / "plain.npz").entries().front().method, 0);
  EXPECT_EQ(NpzReader(dir / "compressed.npz").entries().front().method, 8);
  EXPECT_EQ(readNpz(dir / "compressed.npz").size(), 6u);
}

TEST(Npz, ArchivesWrittenHereLoadInNumpyWithValidCrcs) {
  test::TempDir dir("npz");
  std::vector<double> big(200000);
  std::iota(big.begin(), big.end(), -5.0);
  const std::vector<std::uint32_t> faces = {0, 1, 2, 2, 1, 3};
  const std::vector<double> scalar = {2.5};
  std::map<std::string, NpyArray> arrays;
  arrays["big"] = NpyArray::fromValues<double>({1000, 200}, big);
  arrays["f"] = NpyArray::fromValues<std::uint32_t>({2, 3}, faces, true);
  arrays["s"] = NpyArray::fromValues<double>({}, scalar);
  arrays["empty"] = NpyArray(NpyDType::of<float>(), {0});
  writeNpz(dir / "stored.npz", arrays);
  writeNpz(dir / "deflated.npz", arrays, {.compression = NpzCompression::kDeflated});
  writeNpz(dir / "zip64.npz", arrays,
           {.compression = NpzCompression::kDeflated, .deflateLevel = 1, .forceZip64 = true});
  EXPECT_LT(std::filesystem::file_size(dir / "deflated.npz"),
            std::filesystem::file_size(dir / "stored.npz") / 2);

  const auto r = test::runPython(R"(
import numpy as np, zipfile
d = ')" + dir.path().string() + R"('
for name in ['stored', 'deflated', 'zip64']:
    with zipfile.ZipFile(d + '/' + name + '.npz') as z:
        assert z.testzip() is None, name
        methods = {i.compress_type for i in z.infolist()}
        assert methods == ({0} if name == 'stored' else {8}), (name, methods)
    a = np.load(d + '/' + name + '.npz')
    assert sorted(a.files) == ['big', 'empty', 'f', 's'], a.files
    assert np.array_equal(a['big'], (np.arange(200000) - 5.0).reshape(1000, 200))
    f = a['f']
    assert f.dtype == np.uint32 and f.flags.f_contiguous
    assert np.array_equal(f, np.array([[0, 2, 1], [1, 2, 3]]))
    assert a['s'].shape == () and a['s'] == 2.5
    assert a['empty'].shape == (0,) and a['empty'].dtype == np.float32
print('OK')
)");
  EXPECT_EQ(r.exitCode, 0) << r.output;
  for (const char* name : {"stored.npz", "deflated.npz", "zip64.npz"}) {
    const auto back = readNpz(dir / name);
    EXPECT_EQ(back.at("big").toDoubles(), big) << name;
    EXPECT_EQ(back.at("f").toInt64s(), (std::vector<std::int64_t>{0, 2, 1, 1, 2, 3})) << name;
  }
}

TEST(Npz, CorruptArchivesGiveFormatErrorsNamingTheFile) {
  test::TempDir dir("npz");
  std::vector<double> values(5000);
  std::iota(values.begin(), values.end(), 0.0);
  std::map<std::string, NpyArray> arrays;
  arrays["x"] = NpyArray::fromValues<double>({5000}, values);
  writeNpz(dir / "stored.npz", arrays);
  writeNpz(dir / "deflated.npz", arrays, {.compression = NpzCompression::kDeflated});

  auto expectError = [](const std::filesystem::path& file, auto&& f, const std::string& word) {
    try {
      f();
      ADD_FAILURE() << "expected FormatError for " << file;
    } catch (const FormatError& e) {
      EXPECT_EQ(e.file(), file.string());
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  // One flipped bit inside the stored array data: only the CRC can tell.
  std::string bytes = readBytes(dir / "stored.npz");
  bytes[30 + 5 + 128 + 800] ^= 0x10;
  writeBytes(dir / "crc.npz", bytes);
  expectError(
      dir / "crc.npz", [&] { NpzReader(dir / "crc.npz").read("x"); }, "CRC");

  std::string deflated = readBytes(dir / "deflated.npz");
  deflated[30 + 5 + 40] ^= 0x5a;
  writeBytes(dir / "bad_deflate.npz", deflated);
  expectError(
      dir / "bad_deflate.npz", [&] { NpzReader(dir / "bad_deflate.npz").read("x"); }, "x");

  writeBytes(dir / "truncated.npz", bytes.substr(0, bytes.size() / 2));
  expectError(
      dir / "truncated.npz", [&] { NpzReader r(dir / "truncated.npz"); }, "zip");
  writeBytes(dir / "text.npz", "this is not a zip archive at all, only text");
  expectError(
      dir / "text.npz", [&] { NpzReader r(dir / "text.npz"); }, "zip");
  expectError(
      dir / "stored.npz", [&] { NpzReader(dir / "stored.npz").read("weights"); }, "'weights'");
  expectError(
      dir / "nothere.npz", [&] { NpzReader r(dir / "nothere.npz"); }, "open");

  // A directory that places the entry beyond the central directory.
  std::string lying = readBytes(dir / "stored.npz");
  const auto cd = lying.rfind(std::string("PK\x01\x02", 4));
  ASSERT_NE(cd, std::string::npos);
  lying[cd + 42 + 3] = 0x70;  // local header offset high byte
  writeBytes(dir / "lying.npz", lying);
  expectError(
      dir / "lying.npz", [&] { NpzReader r(dir / "lying.npz"); }, "outside");
}
