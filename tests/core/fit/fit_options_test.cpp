#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/base/error.h"
#include "core/fit/fit_options.h"
#include "core/fit/fit_presets.h"
#include "test_support.h"

namespace s4d::fit {
namespace {

void writeText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

TEST(FitOptions, DefaultsAreValid) {
  FitOptions o;
  EXPECT_NO_THROW(o.check());
  EXPECT_EQ(o.segmentFrames, 100);
  EXPECT_DOUBLE_EQ(o.stableFootSpeed, 0.1);
}

TEST(FitOptions, CheckRefusesBadValues) {
  FitOptions o;
  o.segmentFrames = 2;
  EXPECT_THROW(o.check(), InvalidArgument);
  o = {};
  o.overlapFrames = o.segmentFrames;
  EXPECT_THROW(o.check(), InvalidArgument);
  o = {};
  o.wContact = -1;
  EXPECT_THROW(o.check(), InvalidArgument);
  o = {};
  o.robustScale = std::nan("");
  EXPECT_THROW(o.check(), InvalidArgument);
}

TEST(FitPreset, RoundTripKeepsEveryField) {
  test::TempDir dir("fitpreset");
  FitOptions o;
  o.segmentFrames = 57;
  o.overlapFrames = 7;
  o.wTrans = 3.25;
  o.wMeshToPoints = 0.5;
  o.stableFootSpeed = 0.07;
  o.threads = 1;
  writeFitPreset(dir / "p.json", o);
  const FitOptions r = readFitPreset(dir / "p.json");
  EXPECT_EQ(fitPresetJson(r), fitPresetJson(o));
  EXPECT_EQ(r.segmentFrames, 57);
  EXPECT_DOUBLE_EQ(r.wTrans, 3.25);
  EXPECT_DOUBLE_EQ(r.stableFootSpeed, 0.07);
}

TEST(FitPreset, PartialPresetKeepsBaseValues) {
  test::TempDir dir("fitpreset");
  writeText(dir / "p.json", R"({"w_contact": 2.5, "segment_frames": 40})");
  FitOptions base;
  base.iterations = 9;
  const FitOptions r = readFitPreset(dir / "p.json", base);
  EXPECT_DOUBLE_EQ(r.wContact, 2.5);
  EXPECT_EQ(r.segmentFrames, 40);
  EXPECT_EQ(r.iterations, 9);
}

void expectFormatError(const std::filesystem::path& p, const std::string& needle) {
  try {
    readFitPreset(p);
    FAIL() << "no error for " << p;
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(FitPreset, BadPresetsNameFileAndProblem) {
  test::TempDir dir("fitpreset");
  writeText(dir / "unknown.json", R"({"w_contact": 1, "w_bogus": 2})");
  expectFormatError(dir / "unknown.json", "w_bogus");
  writeText(dir / "type.json", R"({"w_trans": "big"})");
  expectFormatError(dir / "type.json", "w_trans");
  writeText(dir / "int.json", R"({"segment_frames": 10.5})");
  expectFormatError(dir / "int.json", "segment_frames");
  writeText(dir / "range.json", R"({"segment_frames": 1})");
  expectFormatError(dir / "range.json", "segment_frames");
  writeText(dir / "trunc.json", R"({"w_trans": 1, )");
  expectFormatError(dir / "trunc.json", "JSON");
  writeText(dir / "array.json", R"([1, 2])");
  expectFormatError(dir / "array.json", "object");
  EXPECT_THROW(readFitPreset(dir / "missing.json"), FormatError);
}

}  // namespace
}  // namespace s4d::fit

namespace s4d::fit {
namespace {

TEST(FitPresets, BuiltinsAreValidAndDiffer) {
  ASSERT_EQ(builtinFitPresetNames(), (std::vector<std::string>{"default", "fast", "accurate"}));
  for (const auto& n : builtinFitPresetNames()) EXPECT_NO_THROW(builtinFitPreset(n).check()) << n;
  EXPECT_EQ(fitPresetJson(builtinFitPreset("default")), fitPresetJson(FitOptions{}));
  EXPECT_LT(builtinFitPreset("fast").iterations, FitOptions{}.iterations);
  EXPECT_EQ(builtinFitPreset("fast").poseMode, 0);
  EXPECT_GT(builtinFitPreset("accurate").outerRounds, FitOptions{}.outerRounds);
  EXPECT_THROW(builtinFitPreset("magic"), InvalidArgument);
}

TEST(FitPresets, ResolvePrefersAFileThenABuiltinName) {
  test::TempDir dir("fitpresets");
  EXPECT_EQ(fitPresetJson(resolveFitPreset("fast")), fitPresetJson(builtinFitPreset("fast")));
  const auto file = dir.path() / "mine.json";
  FitOptions mine;
  mine.wContact = 3.5;
  writeFitPreset(file, mine);
  EXPECT_DOUBLE_EQ(resolveFitPreset(file.string()).wContact, 3.5);
  try {
    resolveFitPreset((dir.path() / "nope.json").string());
    ADD_FAILURE() << "a missing preset was accepted";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace s4d::fit
