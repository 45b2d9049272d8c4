#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "core/base/error.h"
#include "core/fit/fit_options.h"
#include "core/fit/fit_presets.h"
#include "test_support.h"

namespace s4d::fit {
namespace {

void writeText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

std::string readFileTextForTest(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(FitOptions, DefaultsAreValid) {
  FitOptions o;
  EXPECT_NO_THROW(o.check());
  EXPECT_EQ(o.segmentFrames, 100);
  EXPECT_DOUBLE_EQ(o.stableFootSpeed, 0.2);
  EXPECT_EQ(o.stableFootWindow, 3);
  EXPECT_DOUBLE_EQ(o.stableFootHeight, 0.06);
  EXPECT_DOUBLE_EQ(o.wPenetration, 0.0);
}

TEST(FitOptions, CheckRefusesBadValues) {
  FitOptions o;
  o.segmentFrames = 2;
  EXPECT_THROW(o.check(), InvalidArgument);
  o = {};
  o.overlapFrames = o.segmentFrames;
  EXPECT_THROW(o.check(), InvalidArgument);
  o = {};
  o.stableFootWindow = 0;
  EXPECT_THROW(o.check(), InvalidArgument);
  o = {};
  o.wContact = -1;
  EXPECT_THROW(o.check(), InvalidArgument);
  o = {};
  o.robustScale = std::nan("");
  EXPECT_THROW(o.check(), InvalidArgument);
  o = {};
  o.liftSunkFeet = 2;
  EXPECT_THROW(o.check(), InvalidArgument);
  o = {};
  o.liftHalfWindow = -1;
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

// The same preset written by hand in both syntaxes gives the same options.
TEST(FitPresetYaml, SamePresetInJsonAndYamlGivesIdenticalOptions) {
  test::TempDir dir("fitpreset");
  writeText(dir / "p.json",
            R"({"w_contact": 2.5, "segment_frames": 40, "stable_foot_speed": 0.25,
                "robust_scale": 1e-2, "pose_mode": 2})");
  writeText(dir / "p.yaml",
            "# tuned on seed 3\n"
            "w_contact: 2.5\n"
            "segment_frames: 40\n"
            "stable_foot_speed: 0.25   # m/s\n"
            "robust_scale: 1e-2\n"
            "pose_mode: 2\n");
  const FitOptions j = readFitPreset(dir / "p.json"), y = readFitPreset(dir / "p.yaml");
  EXPECT_EQ(fitPresetJson(y), fitPresetJson(j));
  EXPECT_EQ(y.segmentFrames, 40);
  EXPECT_DOUBLE_EQ(y.robustScale, 0.01);
  EXPECT_NE(fitPresetJson(y), fitPresetJson(FitOptions{}));
  // Flow style and the .yml ending too.
  writeText(dir / "p.yml",
            "{w_contact: 2.5, segment_frames: 40, stable_foot_speed: 0.25, robust_scale: 0.01, "
            "pose_mode: 2}");
  EXPECT_EQ(fitPresetJson(readFitPreset(dir / "p.yml")), fitPresetJson(j));
  EXPECT_EQ(fitPresetJson(resolveFitPreset((dir / "p.yaml").string())), fitPresetJson(j));
}

TEST(FitPresetYaml, WrittenYamlReadsBackEveryFieldExactly) {
  test::TempDir dir("fitpreset");
  FitOptions o;
  o.wTrans = 0.1 + 0.2;  // not a short decimal: the text must keep every bit
  o.sampleResolution = 0.0037;
  o.outerRounds = 5;
  writeFitPreset(dir / "p.YAML", o);
  EXPECT_EQ(readFileTextForTest(dir / "p.YAML").rfind("# SLOPER4D", 0), 0u);
  EXPECT_EQ(fitPresetJson(readFitPreset(dir / "p.YAML")), fitPresetJson(o));
  EXPECT_EQ(readFitPreset(dir / "p.YAML").wTrans, o.wTrans);
}

TEST(FitPresetYaml, BadYamlPresetsNameFileAndKey) {
  test::TempDir dir("fitpreset");
  writeText(dir / "unknown.yaml", "w_contact: 1\nw_bogus: 2\n");
  expectFormatError(dir / "unknown.yaml", "w_bogus");
  writeText(dir / "type.yaml", "w_trans: big\n");
  expectFormatError(dir / "type.yaml", "w_trans");
  writeText(dir / "quoted.yaml", "w_trans: \"1.5\"\n");
  expectFormatError(dir / "quoted.yaml", "w_trans");
  writeText(dir / "list.yaml", "w_trans: [1, 2]\n");
  expectFormatError(dir / "list.yaml", "w_trans");
  writeText(dir / "inf.yaml", "w_trans: .inf\n");
  expectFormatError(dir / "inf.yaml", "w_trans");
  writeText(dir / "null.yaml", "w_trans:\n");
  expectFormatError(dir / "null.yaml", "w_trans");
  writeText(dir / "int.yaml", "segment_frames: 10.5\n");
  expectFormatError(dir / "int.yaml", "segment_frames");
  writeText(dir / "range.yaml", "w_contact: -1\n");
  expectFormatError(dir / "range.yaml", "w_contact");
  writeText(dir / "syntax.yaml", "w_trans: [1, 2\n");
  expectFormatError(dir / "syntax.yaml", "YAML");
  writeText(dir / "seq.yaml", "- 1\n- 2\n");
  expectFormatError(dir / "seq.yaml", "mapping");
  writeText(dir / "empty.yaml", "");
  expectFormatError(dir / "empty.yaml", "mapping");
  EXPECT_THROW(readFitPreset(dir / "missing.yaml"), FormatError);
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
