// C++-written pickles loaded by Python's pickle + numpy, and C++ -> C++ round trips.

#include <gtest/gtest.h>

#include "core/pickle/pickle.h"
#include "python_fixture.h"
#include "test_support.h"

namespace s4d::py {
namespace {

// Python: a strict comparison (types, dtypes with byte order, shapes, memory order, values,
// key order) of the file Python wrote and the one C++ rewrote.
const char* kStrictCompare = R"PY(
def same(a, b, path='root'):
    if type(a) is not type(b):
        raise SystemExit(f'{path}: type {type(a)} != {type(b)}')
    if isinstance(a, np.ndarray):
        # numpy's own _reconstruct path loads big-endian data as native (byte-swapped), so
        # the byte order itself is not compared; the values are.
        if a.dtype.newbyteorder('=') != b.dtype.newbyteorder('=') or a.shape != b.shape:
            raise SystemExit(f'{path}: {a.dtype}{a.shape} != {b.dtype}{b.shape}')
        if a.flags.f_contiguous != b.flags.f_contiguous or a.flags.c_contiguous != b.flags.c_contiguous:
            raise SystemExit(f'{path}: memory order differs')
        if a.dtype == object:
            for i, (x, y) in enumerate(zip(a.ravel(), b.ravel())):
                same(x, y, f'{path}[{i}]')
        elif not np.array_equal(a, b):
            raise SystemExit(f'{path}: values differ')
    elif isinstance(a, np.generic):
        if a.dtype != b.dtype or a.tobytes() != b.tobytes():
            raise SystemExit(f'{path}: scalar {a!r} != {b!r}')
    elif isinstance(a, dict):
        if list(a.keys()) != list(b.keys()):
            raise SystemExit(f'{path}: keys {list(a.keys())} != {list(b.keys())}')
        for k in a:
            same(a[k], b[k], f'{path}.{k}')
    elif isinstance(a, (list, tuple)):
        if len(a) != len(b):
            raise SystemExit(f'{path}: length {len(a)} != {len(b)}')
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f'{path}[{i}]')
    elif a != b:
        raise SystemExit(f'{path}: {a!r} != {b!r}')
)PY";

class CppProtocol : public ::testing::TestWithParam<int> {};

TEST_P(CppProtocol, RewriteOfPythonFileLoadsIdenticallyInPython) {
  test::TempDir dir("pickle-write");
  const auto original = dir / "original.pkl";
  const auto rewritten = dir / "rewritten.pkl";
  auto r = test::runPython(std::string(test::kRichValuePython) + "\npickle.dump(value, open('" +
                           original.string() + "', 'wb'), protocol=5)\n");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const Value v = readPickle(original);
  writePickle(rewritten, v, {.protocol = GetParam()});
  r = test::runPython(std::string(test::kRichValuePython) + kStrictCompare +
                      "\nb = pickle.load(open('" + rewritten.string() +
                      "', 'rb'))\nsame(value, b)\n"
                      "import pickletools\n"
                      "ops = {op.name for op, _, _ in pickletools.genops(open('" +
                      rewritten.string() +
                      "', 'rb').read())}\n"
                      "print('FRAME' in ops, 'BINBYTES' in ops or 'SHORT_BINBYTES' in ops)\n");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const bool p4 = GetParam() == 4, p2 = GetParam() == 2;
  EXPECT_EQ(r.output, std::string(p4 ? "True" : "False") + (p2 ? " False\n" : " True\n"));
  // And C++ reads its own file back to the same Value.
  EXPECT_EQ(readPickle(rewritten), v);
}

INSTANTIATE_TEST_SUITE_P(Protocols, CppProtocol, ::testing::Values(2, 3, 4));

TEST(PickleWrite, ValuesBuiltInCppLoadInPython) {
  test::TempDir dir("pickle-cpp");
  const auto path = dir / "built.pkl";
  Dict d;
  d.set("pose", Value(Array::fromValues<double>({2, 3}, {0.5, 1, 2, 3, 4, -5.25})));
  d.set("mask", Value(Array::fromValues<std::uint16_t>({1, 2}, {7, 65535})));
  d.set("flags", Value(Array::fromValues<bool>({3}, {true, false, true})));
  d.set("empty", Value::list());
  d.set(Value(7), Value("seven"));
  d.set("fps", Value::numpyScalar(Array::fromValues<double>({}, {29.97})));
  d.set("n", Value(std::int64_t{-123456789012}));
  d.set("unicode", Value("\xc3\xa9\xe2\x9c\x93"));
  writePickle(path, Value(d));
  const auto r = test::runPython(
      "import pickle, numpy as np\n"
      "v = pickle.load(open('" +
      path.string() +
      "', 'rb'))\n"
      "assert list(v.keys()) == ['pose', 'mask', 'flags', 'empty', 7, 'fps', 'n', 'unicode'], "
      "v.keys()\n"
      "assert v['pose'].dtype == np.float64 and v['pose'].shape == (2, 3)\n"
      "assert v['pose'].tolist() == [[0.5, 1, 2], [3, 4, -5.25]]\n"
      "assert v['mask'].dtype == np.uint16 and v['mask'].tolist() == [[7, 65535]]\n"
      "assert v['flags'].dtype == np.bool_ and v['flags'].tolist() == [True, False, True]\n"
      "assert v['empty'] == [] and v[7] == 'seven'\n"
      "assert type(v['fps']) is np.float64 and v['fps'] == 29.97\n"
      "assert v['n'] == -123456789012 and v['unicode'] == '\\u00e9\\u2713'\n"
      "print('ok')\n");
  EXPECT_EQ(r.output, "ok\n");
}

TEST(PickleWrite, LargeArraysGoOutsideFramesAndRoundTrip) {
  std::vector<float> values(300000);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(i) * 0.5f;
  const Value v =
      Value::list({Value(Array::fromValues<float>({100000, 3}, values)), Value("tail")});
  const std::string bytes = dumpPickle(v);
  EXPECT_GT(bytes.size(), values.size() * 4);
  const Value back =
      loadPickle({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, "mem");
  EXPECT_EQ(back, v);
  EXPECT_EQ(back.asList()[0].asArray().toVector<float>()[299999], 149999.5f);
}

TEST(PickleWrite, RefusesWhatPythonCouldNotLoad) {
  EXPECT_THROW(dumpPickle(Value("\xff\xfe"), {}), InvalidArgument);
  EXPECT_THROW(dumpPickle(Value(), {.protocol = 1}), InvalidArgument);
  EXPECT_THROW(dumpPickle(Value(), {.protocol = 5}), InvalidArgument);
  Array bad = Array::fromValues<double>({2}, {1, 2});
  bad.shape = {3};
  EXPECT_THROW(dumpPickle(Value(bad)), InvalidArgument);
  Value deep = Value::list();
  for (int i = 0; i < 600; ++i) deep = Value::list({deep});
  EXPECT_THROW(dumpPickle(deep), InvalidArgument);
}

TEST(PickleValue, CopiesAreIndependent) {
  Value a = Value::list({1, 2});
  Value b = a;
  b.mutableList().push_back(3);
  EXPECT_EQ(a.asList().size(), 2u);
  EXPECT_EQ(b.asList().size(), 3u);
  Dict d{{Value("x"), Value(1)}};
  Value dv(d);
  Value dv2 = dv;
  dv2.mutableDict().set("x", 2);
  EXPECT_EQ(dv.asDict().at("x").asInt(), 1);
  EXPECT_EQ(dv2.asDict().at("x").asInt(), 2);
  EXPECT_THROW(a.asDict(), TypeMismatch);
  EXPECT_THROW(Dict().set(Value::list(), 1), TypeMismatch);
}

TEST(PickleValue, BigDictsUseTheHashIndex) {
  Dict d;
  for (int i = 0; i < 5000; ++i) d.set(Value("k" + std::to_string(i)), Value(i));
  for (int i = 0; i < 5000; ++i) d.set(Value(i), Value(-i));
  ASSERT_EQ(d.size(), 10000u);
  EXPECT_EQ(d.at("k4321").asInt(), 4321);
  EXPECT_EQ(d.find(Value(4321.0))->asInt(), -4321);  // 4321.0 == 4321 as a key
  d.set(Value(true), Value("one"));                  // True == 1
  EXPECT_EQ(d.size(), 10000u);
  EXPECT_EQ(d.find(Value(1))->asStr(), "one");
  EXPECT_TRUE(d.erase(Value("k0")));
  EXPECT_EQ(d.find("k0"), nullptr);
  EXPECT_EQ(d.at("k4999").asInt(), 4999);
}

}  // namespace
}  // namespace s4d::py
