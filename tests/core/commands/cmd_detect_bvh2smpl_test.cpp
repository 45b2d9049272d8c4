// The headless `detect` and `bvh2smpl` commands through the registry: outputs, truth scores,
// refusal to overwrite, bad input exit codes.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/commands/command.h"
#include "core/formats/mot_text.h"
#include "core/npz/npz.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "cached_capture.h"
#include "test_support.h"
#include "tests/core/commands/command_runner.h"

namespace s4d::cli {
namespace {

namespace fs = std::filesystem;

int run(const std::string& name, const std::vector<std::string>& args, std::string& out,
        std::string& err) {
  return runNamedCommand(name, args, out, err);
}

TEST(CmdDetect, DetectsOnAGeneratedSequenceAndScoresAgainstTheTruth) {
  test::TempDir dir("cmddetect");
  synth::SynthOptions o = synth::lightSynthOptions(6);
  o.videoWidth = 640;
  o.videoHeight = 360;
  test::generateCaptureCached(o, dir.path());
  std::string out, err;
  ASSERT_EQ(
      run("detect", {dir.path().string(), "--stride", "3", "--scale", "1.5", "--json"}, out, err),
      kExitOk)
      << out << err;
  const auto j = nlohmann::json::parse(out);
  const fs::path written =
      dir.path() / (dir.path().filename().string() + "_detections_hog_mot.txt");
  EXPECT_EQ(j["out"].get<std::string>(), written.string());
  ASSERT_TRUE(fs::is_regular_file(written));
  EXPECT_EQ(readMot(written).size(), j["detections"].get<std::size_t>());
  ASSERT_TRUE(j.contains("truth")) << out;
  EXPECT_GE(j["truth"]["performer"]["recall"].get<double>(), 0.0);
  EXPECT_TRUE(j["truth"].contains("people"));
  std::cout << "[ measured ] detect 640x360 x1.5: " << j.dump() << "\n";

  // A second run refuses to overwrite, unless --force.
  EXPECT_EQ(run("detect", {dir.path().string()}, out, err), kExitUsage);
  EXPECT_NE((out + err).find("--force"), std::string::npos);
  EXPECT_EQ(
      run("detect",
          {dir.path().string(), "--force", "--format", "coco", "--out", (dir / "d.json").string()},
          out, err),
      kExitOk)
      << out << err;
  EXPECT_TRUE(fs::is_regular_file(dir / "d.json"));
}

TEST(CmdDetect, BadInputAndOptions) {
  test::TempDir dir("cmddetect_bad");
  { std::ofstream(dir / "x.mp4") << "not a video"; }
  std::string out, err;
  EXPECT_EQ(run("detect", {(dir / "x.mp4").string()}, out, err), kExitBadInput);
  EXPECT_NE((out + err).find("x.mp4"), std::string::npos);
  EXPECT_EQ(run("detect", {(dir / "x.mp4").string(), "--format", "xml"}, out, err), kExitUsage);
  EXPECT_EQ(run("detect", {(dir / "x.mp4").string(), "--stride", "0"}, out, err), kExitUsage);
}

TEST(CmdBvh2Smpl, ConvertsARealBvhToTheNpzLayout) {
  test::TempDir dir("cmdbvh");
  std::string out, err;
  const std::string bvh = (test::sharedTestData() / "bvh" / "mocapbank_test.bvh").string();
  ASSERT_EQ(run("bvh2smpl", {bvh, "--out", (dir / "m.npz").string(), "--json"}, out, err), kExitOk)
      << out << err;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["skeleton"], "mocapbank");
  EXPECT_EQ(j["frames"], 455);
  EXPECT_NEAR(j["mocap_framerate"].get<double>(), 1 / 0.033333, 1e-6);
  EXPECT_EQ(j["joint_map"]["left_knee"], "LeftKnee");
  NpzReader npz(dir / "m.npz");
  EXPECT_EQ(npz.read("poses").shapeString(), "(455, 72)");
  EXPECT_EQ(npz.read("trans").shapeString(), "(455, 3)");
  EXPECT_EQ(npz.read("betas").shapeString(), "(10,)");
  EXPECT_EQ(npz.read("mocap_framerate").shapeString(), "()");

  EXPECT_EQ(run("bvh2smpl", {bvh, "--out", (dir / "m.npz").string()}, out, err), kExitUsage);
  EXPECT_EQ(run("bvh2smpl", {bvh}, out, err), kExitUsage);  // --out is required
  { std::ofstream(dir / "bad.bvh") << "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0\n"; }
  EXPECT_EQ(
      run("bvh2smpl", {(dir / "bad.bvh").string(), "--out", (dir / "b.npz").string()}, out, err),
      kExitBadInput);
  EXPECT_NE((out + err).find("bad.bvh"), std::string::npos);
}

}  // namespace
}  // namespace s4d::cli
