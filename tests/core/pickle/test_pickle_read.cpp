// Files written by Python's pickle + numpy, read back in C++ with exact values.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/pickle/pickle.h"
#include "python_fixture.h"
#include "test_support.h"

namespace s4d::py {
namespace {

Value writeWithPython(const test::TempDir& dir, int protocol) {
  const auto path = dir / ("rich_p" + std::to_string(protocol) + ".pkl");
  const auto r = test::runPython(
      std::string(test::kRichValuePython) + "\nwith open('" + path.string() +
      "', 'wb') as fh:\n    pickle.dump(value, fh, protocol=" + std::to_string(protocol) + ")\n");
  EXPECT_EQ(r.exitCode, 0) << r.output;
  return readPickle(path);
}

void checkRichValue(const Value& v) {
  ASSERT_TRUE(v.isDict());
  const Dict& d = v.asDict();
  EXPECT_TRUE(d.at("none").isNone());
  EXPECT_EQ(d.at("t"), Value(true));
  EXPECT_EQ(d.at("f"), Value(false));
  EXPECT_EQ(d.at("i").asInt(), 7);
  EXPECT_EQ(d.at("neg").asInt(), -300);
  EXPECT_EQ(d.at("i32").asInt(), INT32_MIN);
  EXPECT_EQ(d.at("big").asInt(), std::int64_t{1} << 40);
  EXPECT_EQ(d.at("min").asInt(), INT64_MIN);
  EXPECT_EQ(d.at("max").asInt(), INT64_MAX);
  EXPECT_EQ(d.at("fl").asFloat(), 1.5);
  EXPECT_EQ(d.at("negfl").asFloat(), -0.1);
  EXPECT_EQ(d.at("s").asStr(), "h\xc3\xa9llo \xe2\x9c\x93 \xf0\x9f\x98\x80");
  EXPECT_EQ(d.at("b").asBytes().data, std::string("\x00\xff"
                                                  "ab",
                                                  4));
  EXPECT_FALSE(d.at("b").asBytes().isByteArray);
  EXPECT_EQ(d.at("ba").asBytes().data, "xy");
  EXPECT_TRUE(d.at("ba").asBytes().isByteArray);
  EXPECT_EQ(d.at("eb").asBytes().data, "");
  // [1, [2, [3, []]], (), (1,), (1, 2, 3, 4)]
  const Value expectedNested =
      Value::list({1, Value::list({2, Value::list({3, Value::list()})}), Value::tuple(),
                   Value::tuple({1}), Value::tuple({1, 2, 3, 4})});
  EXPECT_EQ(d.at("nested"), expectedNested) << d.at("nested").repr();
  EXPECT_TRUE(d.at("empty").isList());
  EXPECT_TRUE(d.at("empty").asList().empty());
  const List& ragged = d.at("ragged").asList();
  ASSERT_EQ(ragged.size(), 3u);
  EXPECT_TRUE(ragged[0].asList().empty());
  EXPECT_EQ(ragged[1].asArray().shape, (std::vector<std::int64_t>{2, 3}));
  EXPECT_EQ(ragged[1].asArray().toVector<double>(), std::vector<double>(6, 0.0));
  ASSERT_NE(d.find(Value(3)), nullptr);
  EXPECT_EQ(d.find(Value(3))->asStr(), "int key");
  ASSERT_NE(d.find(Value::tuple({1, 2})), nullptr);
  EXPECT_EQ(d.find(Value::tuple({1, 2}))->asStr(), "tuple key");
  const Dict& od = d.at("od").asDict();
  ASSERT_EQ(od.size(), 2u);
  EXPECT_EQ(od.items()[0].first.asStr(), "z");
  EXPECT_EQ(od.items()[1].second.asInt(), 2);

  const Array& f = d.at("fortran").asArray();
  EXPECT_TRUE(f.fortranOrder);
  EXPECT_EQ(f.shape, (std::vector<std::int64_t>{3, 4}));
  std::vector<double> iota(12);
  for (int i = 0; i < 12; ++i) iota[i] = i;
  EXPECT_EQ(f.toVector<double>(), iota);  // C order regardless of memory order
  double firstInMemory;
  std::memcpy(&firstInMemory, f.data.data() + 8, 8);
  EXPECT_EQ(firstInMemory, 4.0);  // column-major: (1,0) follows (0,0)

  const Array& obj = d.at("obj").asArray();
  EXPECT_EQ(obj.dtype, DType::Object);
  ASSERT_EQ(obj.objects.size(), 3u);
  EXPECT_EQ(obj.objects[0].asInt(), 1);
  EXPECT_EQ(obj.objects[1].asStr(), "a");
  EXPECT_TRUE(obj.objects[2].isNone());

  EXPECT_TRUE(d.at("sc_f8").isScalar());
  EXPECT_EQ(d.at("sc_f8").asArray().dtype, DType::Float64);
  EXPECT_EQ(d.at("sc_f8").toDouble(), 1.5);
  EXPECT_EQ(d.at("sc_i8").toInt(), -3);
  EXPECT_EQ(d.at("sc_i8").asArray().dtype, DType::Int64);
  EXPECT_EQ(d.at("sc_f4").toDouble(), 0.25);
  EXPECT_EQ(d.at("sc_f4").asArray().dtype, DType::Float32);
  EXPECT_EQ(d.at("sc_b").toInt(), 1);
  EXPECT_EQ(d.at("sc_b").asArray().dtype, DType::Bool);
  EXPECT_TRUE(d.at("zero_d").isArray());
  EXPECT_TRUE(d.at("zero_d").asArray().shape.empty());
  EXPECT_EQ(d.at("zero_d").asArray().toVector<double>(), std::vector<double>{2.5});
  EXPECT_EQ(d.at("empty_arr").asArray().shape, (std::vector<std::int64_t>{0, 3}));
  EXPECT_EQ(d.at("shared1"), Value::list({1, 2}));
  EXPECT_EQ(d.at("shared2"), Value::list({1, 2}));
  const List& longList = d.at("long_list").asList();
  ASSERT_EQ(longList.size(), 2500u);
  EXPECT_EQ(longList[2499].asInt(), 2499);
  const auto big = d.at("big_arr").asArray().toVector<double>();
  ASSERT_EQ(big.size(), 20000u);
  EXPECT_EQ(big[19999], 19999.0);

  for (const char* name : test::kDTypeNames) {
    SCOPED_TRACE(name);
    const Array& a = d.at(std::string("a_") + name).asArray();
    EXPECT_EQ(a.shape, (std::vector<std::int64_t>{2, 3}));
    EXPECT_EQ(a.bigEndian, name[0] == '>');
    EXPECT_EQ(std::string(dtypeName(a.dtype)),
              std::string(name) == "bool" ? "b1" : std::string(name[0] == '>' ? name + 1 : name));
    const std::vector<double> expected = std::string(name) == "bool"
                                             ? std::vector<double>{0, 1, 1, 1, 1, 1}
                                             : std::vector<double>{0, 1, 2, 3, 4, 5};
    EXPECT_EQ(a.toVector<double>(), expected);
    EXPECT_EQ(a.toVector<std::int64_t>()[5], std::string(name) == "bool" ? 1 : 5);
  }
}

class PythonProtocol : public ::testing::TestWithParam<int> {};

TEST_P(PythonProtocol, ReadsEveryTypeWithExactValues) {
  test::TempDir dir("pickle-read");
  checkRichValue(writeWithPython(dir, GetParam()));
}

INSTANTIATE_TEST_SUITE_P(Protocols, PythonProtocol, ::testing::Values(2, 3, 4, 5));

TEST(PickleRead, NumpyFloat16AndSpecialFloats) {
  test::TempDir dir("pickle-half");
  const auto path = dir / "half.pkl";
  const auto r = test::runPython(
      "import pickle, numpy as np\n"
      "v = {'h': np.array([0.5, -2.0, 65504.0, 6e-08], dtype=np.float16),\n"
      "     'inf': float('inf'), 'nan': float('nan')}\n"
      "pickle.dump(v, open('" +
      path.string() + "', 'wb'), protocol=4)\n");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const Value v = readPickle(path);
  const auto h = v.asDict().at("h").asArray().toVector<double>();
  ASSERT_EQ(h.size(), 4u);
  EXPECT_EQ(h[0], 0.5);
  EXPECT_EQ(h[1], -2.0);
  EXPECT_EQ(h[2], 65504.0);
  EXPECT_EQ(h[3], std::ldexp(1.0, -24));  // the subnormal nearest 6e-08
  EXPECT_TRUE(std::isinf(v.asDict().at("inf").asFloat()));
  EXPECT_TRUE(std::isnan(v.asDict().at("nan").asFloat()));
}

TEST(PickleRead, Numpy2ModuleSpellingsAreAccepted) {
  // numpy 2 names its internals numpy._core.*; this numpy is 1.x, so rewrite the names
  // in a protocol-2 pickle (GLOBAL opcodes hold them as plain text).
  test::TempDir dir("pickle-np2");
  const auto path = dir / "np2.pkl";
  const auto r = test::runPython(
      "import pickle, numpy as np\n"
      "data = pickle.dumps({'a': np.arange(3.0), 's': np.int64(4)}, protocol=2)\n"
      "data = data.replace(b'numpy.core.multiarray', b'numpy._core.multiarray')\n"
      "open('" +
      path.string() + "', 'wb').write(data)\n");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const Value v = readPickle(path);
  EXPECT_EQ(v.asDict().at("a").asArray().toVector<double>(), (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(v.asDict().at("s").toInt(), 4);
}

TEST(PickleRead, Protocol5FortranFromBuffer) {
  test::TempDir dir("pickle-p5");
  const auto path = dir / "p5.pkl";
  const auto r = test::runPython(
      "import pickle, numpy as np\n"
      "a = np.asfortranarray(np.arange(24, dtype=np.int32).reshape(2, 3, 4))\n"
      "pickle.dump([a, np.arange(5, dtype='>u2')], open('" +
      path.string() + "', 'wb'), protocol=5)\n");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const Value v = readPickle(path);
  const Array& a = v.asList()[0].asArray();
  EXPECT_TRUE(a.fortranOrder);
  EXPECT_EQ(a.shape, (std::vector<std::int64_t>{2, 3, 4}));
  const auto c = a.toVector<std::int32_t>();
  for (int i = 0; i < 24; ++i) EXPECT_EQ(c[i], i);
  const Array& b = v.asList()[1].asArray();
  EXPECT_TRUE(b.bigEndian);
  EXPECT_EQ(b.toVector<int>(), (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(PickleRead, DuplicateKeysKeepFirstPositionAndLastValue) {
  // Python: {1: 'a', True: 'b', 1.0: 'c'} is {1: 'c'}; SETITEMS with repeated keys behaves so.
  const std::vector<std::uint8_t> data = {
      0x80, 2,   '}',  '(',  'K', 1, 'X', 1, 0, 0, 0,   'a', 0x88, 'X', 1, 0,   0,   0,
      'b',  'G', 0x3f, 0xf0, 0,   0, 0,   0, 0, 0, 'X', 1,   0,    0,   0, 'c', 'u', '.'};
  const Value v = loadPickle(data, "dup.pkl");
  ASSERT_EQ(v.asDict().size(), 1u);
  EXPECT_EQ(v.asDict().items()[0].first.asInt(), 1);
  EXPECT_EQ(v.asDict().items()[0].second.asStr(), "c");
}

}  // namespace
}  // namespace s4d::py
