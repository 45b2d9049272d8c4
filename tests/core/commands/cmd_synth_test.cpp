// The `synth` headless command: options reach the generator, errors map to exit codes.

#include <gtest/gtest.h>

#include <sstream>

#include "core/commands/command.h"
#include "core/synth/synth_options.h"
#include "test_support.h"
#include "tests/core/commands/command_runner.h"

namespace s4d::cli {
namespace {

int run(const std::vector<std::string>& args, std::string& out, std::string& err) {
  return runNamedCommand("synth", args, out, err);
}

TEST(CmdSynth, WritesALightSequenceAndReportsJson) {
  test::TempDir dir("cmdsynth");
  std::string out, err;
  const int code =
      run({"--out", (dir / "seq").string(), "--seconds", "5", "--seed", "3", "--lidar-beams", "16",
           "--lidar-columns", "128", "--video", "160x90", "--fps", "10", "--json"},
          out, err);
  ASSERT_EQ(code, kExitOk) << err;
  EXPECT_NE(out.find("\"lidar_frames\": 100"), std::string::npos) << out;
  // (5 s - 0.35 s) / (1 + 1e-4) * 10 fps -> 46 frames.
  EXPECT_NE(out.find("\"video_frames\": 47"), std::string::npos) << out;
  EXPECT_TRUE(std::filesystem::exists(dir / "seq/seq001_synth_labels.pkl"));
  EXPECT_TRUE(std::filesystem::exists(dir / "seq/ground_truth/sync.json"));
}

TEST(CmdSynth, BadOptionsAreUsageErrorsAndAMissingModelIsBadInput) {
  test::TempDir dir("cmdsynth");
  std::string out, err;
  EXPECT_EQ(run({"--seconds", "5"}, out, err), kExitUsage);  // no --out
  EXPECT_EQ(run({"--out", dir.path().string(), "--video", "12by3"}, out, err), kExitUsage);
  EXPECT_NE(err.find("--video"), std::string::npos) << err;
  EXPECT_EQ(run({"--out", dir.path().string(), "--seconds", "1"}, out, err), kExitUsage);
  EXPECT_EQ(run({"--out", dir.path().string(), "--bogus"}, out, err), kExitUsage);
  EXPECT_EQ(run({"--out", (dir / "s").string(), "--seconds", "5", "--model",
                 (dir / "missing.npz").string()},
                out, err),
            kExitBadInput);
  EXPECT_NE(err.find("missing.npz"), std::string::npos) << err;
}

}  // namespace
}  // namespace s4d::cli
