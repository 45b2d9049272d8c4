#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/base/error.h"
#include "core/base/log.h"
#include "core/formats/bvh.h"
#include "core/formats/coco_json.h"
#include "core/formats/mot_text.h"
#include "core/formats/text_lines.h"
#include "core/formats/trajectory_io.h"
#include "format_test_util.h"
#include "test_support.h"

using namespace s4d;

TEST(TextLines, ParsesNumbersLikeCButWholeTokenOnly) {
  double v = 0;
  EXPECT_TRUE(text::parseDouble(".0083333", v));
  EXPECT_DOUBLE_EQ(v, 0.0083333);
  EXPECT_TRUE(text::parseDouble("-.5", v));
  EXPECT_DOUBLE_EQ(v, -0.5);
  EXPECT_TRUE(text::parseDouble("+2.5e-3", v));
  EXPECT_DOUBLE_EQ(v, 0.0025);
  EXPECT_TRUE(text::parseDouble("9.043680e-12", v));
  EXPECT_DOUBLE_EQ(v, 9.043680e-12);
  EXPECT_TRUE(text::parseDouble("nan", v));
  EXPECT_TRUE(std::isnan(v));
  EXPECT_TRUE(text::parseDouble("-inf", v));
  EXPECT_TRUE(std::isinf(v));
  EXPECT_FALSE(text::parseDouble("1.5x", v));
  EXPECT_FALSE(text::parseDouble("", v));
  EXPECT_FALSE(text::parseDouble("+", v));
  EXPECT_FALSE(text::parseDouble("1e999", v));  // out of range
  EXPECT_FALSE(text::parseDouble("1,5", v));
  std::int64_t i = 0;
  EXPECT_TRUE(text::parseInt64("-42", i));
  EXPECT_EQ(i, -42);
  EXPECT_FALSE(text::parseInt64("4.0", i));
  EXPECT_FALSE(text::parseInt64("99999999999999999999", i));
}

TEST(TextLines, PrintsFixedTrimmedAndShortest) {
  std::string s;
  text::appendFixed(s, 1634710215.1234, 3);
  EXPECT_EQ(s, "1634710215.123");
  s.clear();
  text::appendTrimmed(s, 57.30699999999999, 6);
  EXPECT_EQ(s, "57.307");
  s.clear();
  text::appendTrimmed(s, 399.0, 6);
  EXPECT_EQ(s, "399");
  s.clear();
  text::appendTrimmed(s, -0.0000001, 6);  // rounds to -0.000000
  EXPECT_EQ(s, "0");
  s.clear();
  text::appendTrimmed(s, -1.0, 6);
  EXPECT_EQ(s, "-1");
  s.clear();
  text::appendShortest(s, 0.1 + 0.2);
  double back = 0;
  ASSERT_TRUE(text::parseDouble(s, back));
  EXPECT_EQ(back, 0.1 + 0.2);
  s.clear();
  text::appendFixed(s, 1e300, 2);  // long but exact
  EXPECT_EQ(s.size(), 301u + 3u);
}

TEST(TextLines, CursorCountsLinesAndStripsCarriageReturns) {
  text::LineCursor c("a\r\nb\n\nlast", "f.txt");
  std::string_view line;
  ASSERT_TRUE(c.next(line));
  EXPECT_EQ(line, "a");
  ASSERT_TRUE(c.next(line));
  EXPECT_EQ(line, "b");
  EXPECT_EQ(c.lineNumber(), 2);
  ASSERT_TRUE(c.next(line));
  EXPECT_EQ(line, "");
  EXPECT_FALSE(c.atEnd());
  ASSERT_TRUE(c.next(line));
  EXPECT_EQ(line, "last");
  EXPECT_TRUE(c.atEnd());
  EXPECT_FALSE(c.next(line));
  try {
    c.fail("oops");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_EQ(std::string(e.what()), "f.txt: line 4: oops");
  }
  std::vector<std::string_view> f;
  text::splitCommaOrWhitespace(" 1, 2 ,,3 ", f);
  EXPECT_EQ(f, (std::vector<std::string_view>{"1", "2", "", "3"}));
  text::splitCommaOrWhitespace("1\t2  3", f);
  EXPECT_EQ(f, (std::vector<std::string_view>{"1", "2", "3"}));
}

namespace {
std::vector<std::string>* gMessages = nullptr;
void recordMessage(log::Level level, const std::string& message, void*) {
  if (gMessages && level == log::Level::Warning) gMessages->push_back(message);
}
}  // namespace

TEST(TrajectoryWarnings, OneWarningPerFileForFarFromUnitQuaternions) {
  test::TempDir dir;
  const auto file = dir / "t.tum";
  test::writeText(file, "0 0 0 0 0 0 0 1.0001\n1 0 0 0 0 0 0 2\n2 0 0 0 0 0 0 3\n");
  std::vector<std::string> messages;
  gMessages = &messages;
  log::setSink(&recordMessage, nullptr);
  const Trajectory t = readTumTrajectory(file);
  log::setSink(nullptr, nullptr);
  gMessages = nullptr;
  ASSERT_EQ(t.size(), 3u);
  EXPECT_DOUBLE_EQ(t[2].rotation.w(), 1.0);
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_NE(messages[0].find(file.string()), std::string::npos);
  EXPECT_NE(messages[0].find("2 quaternion(s)"), std::string::npos) << messages[0];
  EXPECT_NE(messages[0].find("line 2"), std::string::npos) << messages[0];
}

TEST(FormatReaders, BvhMotAndCocoRefuseADirectoryByName) {
  test::TempDir dir;
  const auto d = dir.path();
  test::expectFormatError([&] { readBvh(d); }, d, {"is a directory"});
  test::expectFormatError([&] { readMot(d); }, d, {"is a directory"});
  test::expectFormatError([&] { readCocoKeypoints(d); }, d, {"is a directory"});
  test::expectFormatError([&] { readCocoResults(d); }, d, {"is a directory"});
  test::expectFormatError([&] { readBvh(d / "missing.bvh"); }, d / "missing.bvh", {"cannot open"});
}
