// The `track` and `mot-eval` headless commands: on a generated sequence (scored against its
// ground-truth identities) and on the MOTChallenge TUD files.

#include <gtest/gtest.h>

#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/commands/command.h"
#include "core/formats/mot_text.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "cached_capture.h"
#include "test_support.h"
#include "tests/core/commands/command_runner.h"

namespace s4d::cli {
namespace {

int run(const std::string& name, const std::vector<std::string>& args, std::string& out,
        std::string& err) {
  return runNamedCommand(name, args, out, err);
}

TEST(CmdTrack, TracksAGeneratedSequenceAgainstItsTruth) {
  test::TempDir dir("cmdtrack");
  test::generateCaptureCached(synth::lightSynthOptions(6), dir / "seq");
  std::string out, err;
  ASSERT_EQ(
      run("track", {(dir / "seq").string(), "--json", "--out", (dir / "t.txt").string()}, out, err),
      kExitOk)
      << err;
  const auto j = nlohmann::json::parse(out);
  std::cout << "track on a light 6 s sequence: " << j.dump() << "\n";
  EXPECT_GT(j["tracks"].get<int>(), 0);
  ASSERT_TRUE(j.contains("truth"));
  const auto& truth = j["truth"];
  // The detections are the truth's own boxes: a sane tracker associates most of them.
  EXPECT_GT(truth["all"]["mota"].get<double>(), 0.6);
  EXPECT_GT(truth["performer"]["idf1"].get<double>(), 0.6);
  EXPECT_EQ(truth["performer"]["false_positives"].get<int>(), 0);
  EXPECT_GE(truth["performer_tracks"].get<int>(), 1);
  // The file holds exactly the tracked boxes.
  EXPECT_EQ(readMot(dir / "t.txt").size(), j["tracked"].get<std::size_t>());

  // Text output says the same and writes nothing without --out.
  ASSERT_EQ(run("track", {(dir / "seq").string(), "--source", "mot"}, out, err), kExitOk) << err;
  EXPECT_NE(out.find("tracks"), std::string::npos);
  EXPECT_NE(out.find("vs ground truth"), std::string::npos) << out;
}

TEST(CmdTrack, UsageAndBadInput) {
  test::TempDir dir("cmdtrack");
  std::string out, err;
  EXPECT_EQ(run("track", {}, out, err), kExitUsage);
  EXPECT_EQ(run("track", {dir.path().string(), "--source", "xyz"}, out, err), kExitUsage);
  EXPECT_EQ(run("track", {dir.path().string(), "--min-hits", "0"}, out, err), kExitUsage);
  // An empty folder has no detections.
  EXPECT_EQ(run("track", {dir.path().string()}, out, err), kExitBadInput);
  std::filesystem::create_directories(dir / "s2");
  {
    std::ofstream f(dir / "s2" / "s2_tracks_mot.txt");
    f << "1,1,10,10,20,40,1,-1,-1,-1\n1,2,10,";
  }
  EXPECT_EQ(run("track", {(dir / "s2").string()}, out, err), kExitBadInput);
  EXPECT_NE(err.find("s2_tracks_mot.txt"), std::string::npos) << err;
}

TEST(CmdMotEval, TudCampusJsonAndErrors) {
  const auto tud = test::sharedTestData() / "mot" / "TUD-Campus";
  std::string out, err;
  ASSERT_EQ(
      run("mot-eval", {(tud / "gt.txt").string(), (tud / "test.txt").string(), "--json"}, out, err),
      kExitOk)
      << err;
  const auto j = nlohmann::json::parse(out);
  EXPECT_NEAR(j["mota"].get<double>(), 0.526462, 1e-5);
  EXPECT_NEAR(j["idf1"].get<double>(), 0.557659, 1e-5);
  EXPECT_EQ(j["num_switches"].get<int>(), 7);
  ASSERT_EQ(run("mot-eval", {(tud / "gt.txt").string(), (tud / "test.txt").string()}, out, err),
            kExitOk);
  EXPECT_NE(out.find("MOTA 0.526"), std::string::npos) << out;
  // A looser threshold matches more.
  ASSERT_EQ(run("mot-eval",
                {(tud / "gt.txt").string(), (tud / "test.txt").string(), "--iou", "0.3", "--json"},
                out, err),
            kExitOk);
  EXPECT_GT(nlohmann::json::parse(out)["mota"].get<double>(), 0.526462);
  EXPECT_EQ(run("mot-eval", {(tud / "gt.txt").string()}, out, err), kExitUsage);
  EXPECT_EQ(run("mot-eval", {(tud / "gt.txt").string(), (tud / "test.txt").string(), "--iou", "2"},
                out, err),
            kExitUsage);
  EXPECT_EQ(run("mot-eval", {(tud / "gt.txt").string(), (tud / "nope.txt").string()}, out, err),
            kExitBadInput);
  EXPECT_NE(err.find("nope.txt"), std::string::npos) << err;
}

}  // namespace
}  // namespace s4d::cli

namespace s4d::cli {
namespace {

// Measurement, not run by default (about a minute): the tracker alone on longer generated
// sequences, three seeds. Run with --gtest_also_run_disabled_tests to print the figures.
TEST(CmdTrack, DISABLED_MeasureOnLongerSequences) {
  for (std::uint64_t seed : {1, 2, 3}) {
    test::TempDir dir("cmdtrackm");
    NullJobContext job;
    synth::SynthOptions o = synth::lightSynthOptions(30);
    o.seed = seed;
    test::generateCaptureCached(o, dir / "seq");
    std::string out, err;
    ASSERT_EQ(run("track", {(dir / "seq").string(), "--json"}, out, err), kExitOk) << err;
    const auto j = nlohmann::json::parse(out);
    std::cout << "seed " << seed << ": " << j.dump() << "\n";
    EXPECT_GT(j["truth"]["all"]["mota"].get<double>(), 0.6);
  }
}

}  // namespace
}  // namespace s4d::cli
