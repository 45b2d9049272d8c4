// <seq>_labels_mask.pkl: files written by numpy read in C++ with exact pixels, C++-written
// files checked in Python (dtype, shape, [] frames, kept keys), bad input.

#include <gtest/gtest.h>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/labels/label_masks.h"
#include "core/pickle/pickle.h"
#include "test_support.h"

namespace s4d::labels {
namespace {

std::string pyPath(const std::filesystem::path& p) {
  return "r'" + p.string() + "'";
}

void python(const std::string& script) {
  const auto r = test::runPython(script);
  ASSERT_EQ(r.exitCode, 0) << r.output;
}

template <typename F>
std::string formatErrorOf(F&& f) {
  try {
    f();
  } catch (const FormatError& e) {
    return e.what();
  }
  return "(no FormatError)";
}

TEST(LabelMasks, ReadsNumpyWrittenMasksWithExactPixels) {
  test::TempDir dir("masks-read");
  for (int protocol : {2, 4, 5}) {
    const auto path = dir / ("seq_labels_mask_p" + std::to_string(protocol) + ".pkl");
    python(R"PY(
import pickle, numpy as np
m0 = np.array([[0, 1], [2, 3], [65535, 1079]], dtype=np.uint16)
m3 = np.asfortranarray(np.array([[10, 20], [30, 40]], dtype=np.uint16))
m4 = np.array([[5, 6]], dtype='>u2')
m5 = np.array([[7, 8], [9, 10]], dtype=np.int64)
masks = [m0, [], np.zeros((0, 2), np.uint16), m3, m4, m5]
pickle.dump({'masks': masks, 'note': 'kept'}, open()PY" +
           pyPath(path) + ", 'wb'), protocol=" + std::to_string(protocol) + ")\n");
    const LabelMasks m = readLabelMasks(path);
    ASSERT_EQ(m.masks.size(), 6u) << protocol;
    EXPECT_EQ(m.masks[0], (FrameMask{{0, 1}, {2, 3}, {65535, 1079}}));
    EXPECT_TRUE(m.masks[1].empty());
    EXPECT_TRUE(m.masks[2].empty());
    EXPECT_EQ(m.masks[3], (FrameMask{{10, 20}, {30, 40}}));  // Fortran order, C-order rows
    EXPECT_EQ(m.masks[4], (FrameMask{{5, 6}}));              // big-endian
    EXPECT_EQ(m.masks[5], (FrameMask{{7, 8}, {9, 10}}));     // int64 from another tool
    EXPECT_EQ(m.original.asDict().at("note").asStr(), "kept");
  }
}

TEST(LabelMasks, WrittenFileLoadsInPythonAsUInt16ArraysAndEmptyLists) {
  test::TempDir dir("masks-write");
  LabelMasks m;
  m.masks = {{{1, 2}, {3, 4}}, {}, {{65535, 0}}};
  const auto path = dir / "seq_labels_mask.pkl";
  writeLabelMasks(path, m);
  python(R"PY(
import pickle, numpy as np
d = pickle.load(open()PY" +
         pyPath(path) + R"PY(, 'rb'))
assert list(d.keys()) == ['masks'], d.keys()
ms = d['masks']
assert isinstance(ms, list) and len(ms) == 3
assert ms[0].dtype == np.uint16 and ms[0].shape == (2, 2), (ms[0].dtype, ms[0].shape)
assert ms[0].tolist() == [[1, 2], [3, 4]]
assert ms[1] == [] and isinstance(ms[1], list)
assert ms[2].dtype == np.uint16 and ms[2].tolist() == [[65535, 0]]
)PY");
}

TEST(LabelMasks, RoundTripKeepsUnknownKeysAndPixels) {
  test::TempDir dir("masks-roundtrip");
  const auto src = dir / "src.pkl";
  python(R"PY(
import pickle, numpy as np
pickle.dump({'version': 2, 'masks': [np.array([[4, 5]], np.uint16), []], 'extra': {'a': [1]}},
            open()PY" +
         pyPath(src) + ", 'wb'), protocol=3)\n");
  LabelMasks m = readLabelMasks(src);
  m.masks.push_back({{9, 9}});
  const auto out = dir / "out.pkl";
  writeLabelMasks(out, m);
  const LabelMasks back = readLabelMasks(out);
  EXPECT_EQ(back.masks, m.masks);
  python(R"PY(
import pickle, numpy as np
d = pickle.load(open()PY" +
         pyPath(out) + R"PY(, 'rb'))
assert list(d.keys()) == ['version', 'masks', 'extra'], d.keys()
assert d['version'] == 2 and d['extra'] == {'a': [1]}
assert [x.tolist() if isinstance(x, np.ndarray) else x for x in d['masks']] == [[[4, 5]], [], [[9, 9]]]
)PY");
}

TEST(LabelMasks, BadInputNamesFileAndKey) {
  test::TempDir dir("masks-bad");
  struct Case {
    const char* name;
    const char* expr;
    const char* expected;
  };
  const Case cases[] = {
      {"nokey", "{'mask': []}", "masks"},
      {"notlist", "{'masks': 3}", "masks"},
      {"shape", "{'masks': [np.zeros((3, 3), np.uint16)]}", "masks[0]"},
      {"float", "{'masks': [[], np.zeros((2, 2), np.float32)]}", "masks[1]"},
      {"range", "{'masks': [np.array([[70000, 1]], np.int32)]}", "masks[0]"},
      {"negative", "{'masks': [np.array([[-1, 1]], np.int64)]}", "masks[0]"},
      {"ragged", "{'masks': [[[1, 2], [3]]]}", "masks[0]"},
      {"root", "[1, 2]", "dict"},
  };
  std::string script = "import pickle, numpy as np\n";  // one Python start for all cases
  for (const Case& c : cases) {
    script += "pickle.dump(" + std::string(c.expr) + ", open(" +
              pyPath(dir / (std::string(c.name) + ".pkl")) + ", 'wb'), protocol=4)\n";
  }
  python(script);
  for (const Case& c : cases) {
    const auto path = dir / (std::string(c.name) + ".pkl");
    const std::string msg = formatErrorOf([&] { readLabelMasks(path); });
    EXPECT_NE(msg.find(path.string()), std::string::npos) << c.name << ": " << msg;
    EXPECT_NE(msg.find(c.expected), std::string::npos) << c.name << ": " << msg;
  }
}

TEST(LabelMasks, TruncatedAndMissingFilesAreFormatErrors) {
  test::TempDir dir("masks-trunc");
  const auto good = dir / "good.pkl";
  writeLabelMasks(good, LabelMasks{{{{1, 2}, {3, 4}}, {}}, {}});
  const auto bytes = readFileBytes(good);
  for (std::size_t keep : {std::size_t{0}, std::size_t{5}, bytes.size() / 2, bytes.size() - 1}) {
    const auto cut = dir / ("cut" + std::to_string(keep) + ".pkl");
    writeFileAtomic(cut, std::string_view(reinterpret_cast<const char*>(bytes.data()), keep));
    const std::string msg = formatErrorOf([&] { readLabelMasks(cut); });
    EXPECT_NE(msg.find(cut.string()), std::string::npos) << keep << ": " << msg;
  }
  const auto missing = dir / "missing.pkl";
  EXPECT_NE(formatErrorOf([&] { readLabelMasks(missing); }).find(missing.string()),
            std::string::npos);
}

}  // namespace
}  // namespace s4d::labels
