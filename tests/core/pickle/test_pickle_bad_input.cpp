// Hostile and broken input: every case is a FormatError naming the file, never a crash.

#include <gtest/gtest.h>

#include <random>

#include "core/base/file_util.h"
#include "core/pickle/pickle.h"
#include "test_support.h"

namespace s4d::py {
namespace {

using Bytes = std::vector<std::uint8_t>;

std::string problemOf(const Bytes& data) {
  try {
    loadPickle(data, "bad.pkl");
  } catch (const FormatError& e) {
    EXPECT_EQ(e.file(), "bad.pkl");
    return e.problem();
  }
  ADD_FAILURE() << "no FormatError";
  return "";
}

Bytes fromString(const std::string& s) {
  return Bytes(s.begin(), s.end());
}

TEST(PickleBadInput, ClearMessagesWithByteOffsets) {
  EXPECT_EQ(problemOf({}), "byte 0: empty file");
  EXPECT_EQ(problemOf({0x80, 4, ']'}), "byte 3: truncated: the pickle ends without STOP");
  EXPECT_EQ(problemOf({0x80, 9, 'N', '.'}), "byte 0 (PROTO): unsupported pickle protocol 9");
  EXPECT_EQ(problemOf({0x80, 2, 0xff, '.'}), "byte 2: unknown or unsupported opcode 0xff");
  EXPECT_EQ(problemOf({0x80, 2, 'a', '.'}), "byte 2 (APPEND): stack underflow");
  EXPECT_EQ(problemOf({0x80, 2, 'h', 5, '.'}), "byte 2 (BINGET): memo key 5 was never stored");
  EXPECT_EQ(problemOf({0x80, 2, 'e', '.'}), "byte 2 (APPENDS): no MARK on the stack");
  EXPECT_EQ(problemOf({0x80, 2, '.'}), "byte 2 (STOP): STOP with an empty stack");
  EXPECT_EQ(problemOf({0x80, 2, 'J', 1, 2}),
            "byte 2 (BININT): truncated: needs 4 bytes, 2 left in the file");
  // A lying length: BINUNICODE claims 4 GiB.
  EXPECT_NE(problemOf({0x80, 3, 'X', 0xff, 0xff, 0xff, 0xff, 'a', '.'}).find("remain in the file"),
            std::string::npos);
  EXPECT_NE(problemOf({0x80, 4, 0x8e, 0, 0, 0, 0, 0, 0, 0, 0x40, '.'}).find("byte 2"),
            std::string::npos);
  EXPECT_EQ(problemOf({0x80, 2, 'X', 2, 0, 0, 0, 0xc3, 0x28, '.'}),
            "byte 2 (BINUNICODE): string is not valid UTF-8");
  EXPECT_EQ(problemOf({0x80, 2, 0x8a, 9, 0, 0, 0, 0, 0, 0, 0, 0x80, 0, '.'}),
            "byte 2 (LONG1): integer does not fit in 64 bits");
  EXPECT_EQ(problemOf({0x80, 2, '}', ']', 'N', 's', '.'}),
            "byte 5 (SETITEM): unhashable dict key of type list");
  EXPECT_EQ(
      problemOf({0x80, 5, 0x97, '.'}),
      "byte 2 (NEXT_BUFFER): out-of-band buffers (protocol 5 buffer_callback) are not supported; "
      "pickle the data in-band");
}

TEST(PickleBadInput, OnlyWhitelistedGlobals) {
  EXPECT_EQ(
      problemOf(fromString("\x80\x02"
                           "cos\nsystem\nX\x02\x00\x00\x00lsR.")),
      "byte 2 (GLOBAL): global 'os.system' is not allowed (only numpy arrays and basic Python "
      "types are read)");
  EXPECT_NE(problemOf(fromString("\x80\x02"
                                 "cbuiltins\neval\n."))
                .find("'builtins.eval' is not allowed"),
            std::string::npos);
  // A whitelisted global as a plain value.
  EXPECT_NE(problemOf(fromString("\x80\x02"
                                 "cnumpy\nndarray\n."))
                .find("global used as a plain value"),
            std::string::npos);
}

TEST(PickleBadInput, RecursiveAndDeepStructuresAreRefused) {
  // l = []; l.append(l)
  EXPECT_EQ(problemOf({0x80, 2, ']', 'q', 0, 'h', 0, 'a', '.'}),
            "byte 8 (STOP): self-containing (recursive) structures are not supported");
  Bytes deep = {0x80, 2};
  for (int i = 0; i < 100000; ++i) deep.push_back(']');
  for (int i = 0; i < 99999; ++i) deep.push_back('a');
  deep.push_back('.');
  EXPECT_NE(problemOf(deep).find("nested deeper than 512"), std::string::npos);
  Bytes deepTuple = {0x80, 2, 'N'};
  for (int i = 0; i < 100000; ++i) deepTuple.push_back(0x85);  // TUPLE1
  deepTuple.push_back('.');
  EXPECT_NE(problemOf(deepTuple).find("nested deeper"), std::string::npos);
  // Deep chains left behind on the stack of a truncated file are released without recursion.
  deep.pop_back();
  deep.resize(deep.size() - 50000);
  EXPECT_NE(problemOf(deep).find("without STOP"), std::string::npos);
}

TEST(PickleBadInput, LyingNumpyHeaders) {
  test::TempDir dir("pickle-bad");
  const auto path = dir / "a.pkl";
  const auto r = test::runPython(
      "import pickle, numpy as np\npickle.dump(np.arange(6.0).reshape(2, 3), open('" +
      path.string() + "', 'wb'), protocol=3)\n");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  Bytes good = readFileBytes(path);
  // Change the shape (2,3) -> (2,4): the data no longer fits.
  Bytes shape = good;
  for (std::size_t i = 0; i + 3 < shape.size(); ++i)
    if (shape[i] == 'K' && shape[i + 1] == 2 && shape[i + 2] == 'K' && shape[i + 3] == 3)
      shape[i + 3] = 4;
  EXPECT_NE(problemOf(shape).find("numpy array data has 48 bytes, shape (2,4) of f8 needs 64"),
            std::string::npos);
  // dtype 'f8' -> 'U8' (unsupported) and 'f8' -> 'c8'.
  for (const char* replacement : {"U8", "c8"}) {
    Bytes dt = good;
    for (std::size_t i = 0; i + 1 < dt.size(); ++i)
      if (dt[i] == 'f' && dt[i + 1] == '8') {
        dt[i] = static_cast<std::uint8_t>(replacement[0]);
        dt[i + 1] = static_cast<std::uint8_t>(replacement[1]);
      }
    EXPECT_NE(problemOf(dt).find(std::string("numpy dtype '") + replacement + "' is not supported"),
              std::string::npos);
  }
  // Every truncation is an error, never a crash.
  for (std::size_t n = 0; n < good.size(); ++n) {
    Bytes cut(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n));
    EXPECT_THROW(loadPickle(cut, "cut.pkl"), FormatError) << n;
  }
}

TEST(PickleBadInput, RandomCorruptionNeverCrashes) {
  test::TempDir dir("pickle-fuzz");
  const auto path = dir / "f.pkl";
  const auto r = test::runPython(
      "import pickle, numpy as np\npickle.dump({'a': [np.zeros((3, 2), np.float32), np.int64(3)], "
      "'b': {1: 'x'}, "
      "'c': (1.5, b'zz', None)}, open('" +
      path.string() + "', 'wb'), protocol=4)\n");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const Bytes good = readFileBytes(path);
  std::mt19937 rng(1234);
  int errors = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    Bytes b = good;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < flips; ++k) b[rng() % b.size()] = static_cast<std::uint8_t>(rng());
    try {
      loadPickle(b, "fuzz.pkl");
    } catch (const FormatError&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, 1000);  // most corruptions are detected; none may crash
}

}  // namespace
}  // namespace s4d::py
