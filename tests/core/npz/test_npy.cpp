// .npy: files written by numpy read exactly, files written here load in numpy exactly, and
// bad files give a FormatError naming the file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/base/error.h"
#include "core/npz/npy.h"
#include "test_support.h"

using namespace s4d;

namespace {

// The values both sides agree on: element i of a (3, 4) array of the given kind.
double expectedValue(char kind, int i) {
  switch (kind) {
    case 'b':
      return i % 3 == 0 ? 1 : 0;
    case 'u':
      return (i * 7) % 11 + (i == 11 ? 200 : 0);
    case 'i':
      return (i * 7) % 11 - 5;
    default:
      return i * 0.5 - 3.25;
  }
}

void writeBytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

std::string readBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

template <class F>
void expectFormatErrorNaming(const std::filesystem::path& file, F&& f, const std::string& word) {
  try {
    f();
    FAIL() << "expected FormatError for " << file;
  } catch (const FormatError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Npy, ReadsEveryDtypeAndByteOrderWrittenByNumpy) {
  test::TempDir dir("npy");
  const std::string script = R"(
import numpy as np, sys
out = sys.argv[1] if len(sys.argv) > 1 else ')" +
                             dir.path().string() + R"('
i = np.arange(12)
vals = {'b': i % 3 == 0, 'u': (i * 7) % 11 + np.where(i == 11, 200, 0),
        'i': (i * 7) % 11 - 5, 'f': i * 0.5 - 3.25}
for code in ['|b1', '|u1', '<u2', '>u2', '<u4', '>u4', '<u8', '>u8', '|i1', '<i2', '>i2',
             '<i4', '>i4', '<i8', '>i8', '<f4', '>f4', '<f8', '>f8']:
    a = vals[code[1]].astype(np.dtype(code)).reshape(3, 4)
    np.save(out + '/' + code[1:] + ('_be' if code[0] == '>' else '') + '.npy', a)
print('OK')
)";
  const auto r = test::runPython(script);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    const NpyArray a = readNpy(entry.path());
    const std::string stem = entry.path().stem().string();
    SCOPED_TRACE(stem);
    EXPECT_EQ(a.shape(), (std::vector<std::uint64_t>{3, 4}));
    EXPECT_EQ(static_cast<char>(a.dtype().kind), stem[0]);
    EXPECT_EQ(a.dtype().itemSize, stem[1] - '0');
    const auto d = a.toDoubles();
    const auto fl = a.toFloats();
    const auto i64 = a.toInt64s();
    for (int i = 0; i < 12; ++i) {
      EXPECT_EQ(d[i], expectedValue(stem[0], i)) << i;
      EXPECT_EQ(fl[i], static_cast<float>(expectedValue(stem[0], i)));
      if (stem[0] != 'f') {
        EXPECT_EQ(i64[i], static_cast<std::int64_t>(expectedValue(stem[0], i)));
      }
    }
    ++files;
  }
  EXPECT_EQ(files, 19);
}

TEST(Npy, ReadsFortranOrderZeroDimEmptyAndVersions2And3) {
  test::TempDir dir("npy");
  const auto r = test::runPython(R"(
import numpy as np
d = ')" + dir.path().string() + R"('
a = np.arange(24, dtype='<f8').reshape(2, 3, 4)
np.save(d + '/fortran.npy', np.asfortranarray(a))
np.save(d + '/fortran_i2_be.npy', np.asfortranarray(a.astype('>i2')[0]))
np.save(d + '/scalar.npy', np.float64(3.5))
np.save(d + '/empty.npy', np.zeros((0, 3), dtype='<f4'))
for v in [(2, 0), (3, 0)]:
    with open(d + '/v%d.npy' % v[0], 'wb') as f:
        np.lib.format.write_array(f, a.astype('<i4'), version=v)
print('OK')
)");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const NpyArray f = readNpy(dir / "fortran.npy");
  EXPECT_TRUE(f.fortranOrder());
  EXPECT_EQ(f.shapeString(), "(2, 3, 4)");
  const auto v = f.toDoubles();
  for (int i = 0; i < 24; ++i) EXPECT_EQ(v[i], i);
  EXPECT_EQ(f.valueAt(13), 13.0);

  const NpyArray f2 = readNpy(dir / "fortran_i2_be.npy");
  EXPECT_TRUE(f2.fortranOrder());
  const auto v2 = f2.toInt64s();
  for (int i = 0; i < 12; ++i) EXPECT_EQ(v2[i], i);

  const NpyArray s = readNpy(dir / "scalar.npy");
  EXPECT_EQ(s.ndim(), 0u);
  EXPECT_EQ(s.count(), 1u);
  EXPECT_EQ(s.shapeString(), "()");
  EXPECT_EQ(s.toDoubles().at(0), 3.5);

  const NpyArray e = readNpy(dir / "empty.npy");
  EXPECT_EQ(e.shapeString(), "(0, 3)");
  EXPECT_EQ(e.count(), 0u);
  EXPECT_TRUE(e.toDoubles().empty());

  for (const char* name : {"v2.npy", "v3.npy"}) {
    const NpyArray a = readNpy(dir / name);
    EXPECT_EQ(a.dtype(), (NpyDType{NpyKind::Int, 4}));
    EXPECT_EQ(a.toDoubles().at(23), 23.0) << name;
  }
}

TEST(Npy, FilesWrittenHereLoadInNumpyExactly) {
  test::TempDir dir("npy");
  const std::vector<double> d = {1.5, -2.25, 1e300, 0, 5e-324, 7};
  writeNpy(dir / "f8.npy", NpyArray::fromValues<double>({2, 3}, d));
  const std::vector<float> f = {0.1f, -3.0f, 1e30f};
  writeNpy(dir / "f4.npy", NpyArray::fromValues<float>({3}, f));
  const std::vector<std::int64_t> i = {-9000000000000000000ll, 1, 2, 3};
  writeNpy(dir / "i8_fortran.npy", NpyArray::fromValues<std::int64_t>({2, 2}, i, true));
  const std::vector<std::uint16_t> u = {65535, 0, 17};
  writeNpy(dir / "u2.npy", NpyArray::fromValues<std::uint16_t>({3, 1}, u));
  const std::uint8_t braw[] = {1, 0, 1};
  NpyArray ba(NpyDType::of<bool>(), {3});
  std::memcpy(ba.mutableBytes().data(), braw, 3);
  writeNpy(dir / "b1.npy", ba);
  const std::vector<double> scalar = {42.0};
  writeNpy(dir / "scalar.npy", NpyArray::fromValues<double>({}, scalar));
  writeNpy(dir / "empty.npy", NpyArray(NpyDType::of<std::int8_t>(), {4, 0}));
  // Only a header over 64 KiB needs format 2.0: numpy cannot make such an array (ndim <= 32)
  // but reads the header.
  std::vector<std::uint64_t> many(23000, 1);
  const std::vector<std::int32_t> one = {-7};
  writeNpy(dir / "v2.npy", NpyArray::fromValues<std::int32_t>(many, one));

  const auto r = test::runPython(R"(
import numpy as np
d = ')" + dir.path().string() + R"('
def same(name, expected):
    a = np.load(d + '/' + name)
    e = np.asarray(expected)
    assert a.dtype == e.dtype, (name, a.dtype, e.dtype)
    assert a.shape == e.shape, (name, a.shape, e.shape)
    assert np.array_equal(a, e), (name, a, e)
    return a
same('f8.npy', np.array([[1.5, -2.25, 1e300], [0, 5e-324, 7]]))
same('f4.npy', np.array([0.1, -3.0, 1e30], dtype=np.float32))
a = same('i8_fortran.npy', np.array([[-9000000000000000000, 2], [1, 3]], dtype=np.int64))
assert a.flags.f_contiguous
same('u2.npy', np.array([[65535], [0], [17]], dtype=np.uint16))
same('b1.npy', np.array([True, False, True]))
same('scalar.npy', np.array(42.0))
same('empty.npy', np.zeros((4, 0), dtype=np.int8))
with open(d + '/v2.npy', 'rb') as fh:
    assert np.lib.format.read_magic(fh) == (2, 0)
    shape, fortran, dtype = np.lib.format.read_array_header_2_0(fh, max_header_size=10**6)
    assert shape == (1,) * 23000 and not fortran and dtype == np.int32
    assert fh.tell() % 64 == 0 and np.frombuffer(fh.read(), dtype='<i4')[0] == -7
with open(d + '/f8.npy', 'rb') as fh:
    head = fh.read(10)
    assert head[6] == 1 and (10 + head[8] + 256 * head[9]) % 64 == 0
print('OK')
)");
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("OK"), std::string::npos) << r.output;
  // And back in C++.
  EXPECT_EQ(readNpy(dir / "i8_fortran.npy").toInt64s(),
            (std::vector<std::int64_t>{-9000000000000000000ll, 2, 1, 3}));
  EXPECT_EQ(readNpy(dir / "v2.npy").toDoubles(), std::vector<double>{-7});
}

TEST(Npy, BadFilesGiveFormatErrorsNamingTheFile) {
  test::TempDir dir("npy");
  const std::vector<double> d = {1, 2, 3, 4};
  writeNpy(dir / "good.npy", NpyArray::fromValues<double>({4}, d));
  const std::string good = readBytes(dir / "good.npy");

  writeBytes(dir / "truncated.npy", good.substr(0, good.size() - 5));
  expectFormatErrorNaming(
      dir / "truncated.npy", [&] { readNpy(dir / "truncated.npy"); }, "truncated");
  writeBytes(dir / "short_header.npy", good.substr(0, 20));
  expectFormatErrorNaming(
      dir / "short_header.npy", [&] { readNpy(dir / "short_header.npy"); }, "header");
  std::string magic = good;
  magic[1] = 'X';
  writeBytes(dir / "magic.npy", magic);
  expectFormatErrorNaming(
      dir / "magic.npy", [&] { readNpy(dir / "magic.npy"); }, "magic");

  auto withHeader = [&](const std::string& dict, const std::string& data) {
    std::string h = "\x93NUMPY";
    h += '\x01';
    h += '\x00';
    h += static_cast<char>(dict.size() & 0xff);
    h += static_cast<char>(dict.size() >> 8);
    return h + dict + data;
  };
  // A lying header: 10^11 doubles are refused before anything is allocated.
  writeBytes(dir / "huge.npy",
             withHeader("{'descr': '<f8', 'fortran_order': False, 'shape': (100000000000,), }\n",
                        std::string(64, '\0')));
  expectFormatErrorNaming(
      dir / "huge.npy", [&] { readNpy(dir / "huge.npy"); }, "limit");
  writeBytes(dir / "lying.npy",
             withHeader("{'descr': '<f8', 'fortran_order': False, 'shape': (1000, 1000), }\n",
                        std::string(64, '\0')));
  expectFormatErrorNaming(
      dir / "lying.npy", [&] { readNpy(dir / "lying.npy"); }, "truncated");
  writeBytes(dir / "complex.npy",
             withHeader("{'descr': '<c16', 'fortran_order': False, 'shape': (1,), }\n",
                        std::string(16, '\0')));
  expectFormatErrorNaming(
      dir / "complex.npy", [&] { readNpy(dir / "complex.npy"); }, "c16");
  writeBytes(dir / "object.npy",
             withHeader("{'descr': '|O', 'fortran_order': False, 'shape': (1,), }\n",
                        std::string(8, '\0')));
  expectFormatErrorNaming(
      dir / "object.npy", [&] { readNpy(dir / "object.npy"); }, "dtype");
  writeBytes(dir / "garbage_dict.npy",
             withHeader("{'descr': '<f8', 'shape': (1,) }\n", "12345678"));
  expectFormatErrorNaming(
      dir / "garbage_dict.npy", [&] { readNpy(dir / "garbage_dict.npy"); }, "fortran_order");
  writeBytes(dir / "trailing.npy", good + "xx");
  expectFormatErrorNaming(
      dir / "trailing.npy", [&] { readNpy(dir / "trailing.npy"); }, "after the array");
  expectFormatErrorNaming(
      dir / "missing.npy", [&] { readNpy(dir / "missing.npy"); }, "open");
}

TEST(Npy, ShapeAndFiniteChecksNameFileAndArray) {
  test::TempDir dir("npy");
  const std::vector<double> d = {1, 2, NAN, 4, 5, 6};
  writeNpy(dir / "weights.npy", NpyArray::fromValues<double>({2, 3}, d));
  const NpyArray a = readNpy(dir / "weights.npy");
  EXPECT_NO_THROW(a.expectShape({2, 3}));
  EXPECT_NO_THROW(a.expectShape({-1, 3}));
  try {
    a.expectShape({24, -1});
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_EQ(e.file(), (dir / "weights.npy").string());
    EXPECT_NE(e.problem().find("'weights'"), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find("(2, 3)"), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find("(24, any)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(a.expectNdim(3), FormatError);
  try {
    a.expectFinite();
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(e.problem().find("element 2"), std::string::npos) << e.what();
  }
}
