// The `segment` headless command on a generated sequence (scored against its true human point
// indices) and on bad input.

#include <gtest/gtest.h>

#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/base/file_util.h"
#include "core/commands/command.h"
#include "core/points/human_points_io.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "cached_capture.h"
#include "test_support.h"
#include "tests/core/commands/command_runner.h"

namespace s4d::cli {
namespace {

int run(const std::vector<std::string>& args, std::string& out, std::string& err) {
  return runNamedCommand("segment", args, out, err);
}

TEST(CmdSegment, SegmentsAGeneratedSequenceAndScoresIt) {
  test::TempDir dir("cmdsegment");
  test::generateCaptureCached(synth::lightSynthOptions(6), dir / "seq");
  std::string out, err;
  ASSERT_EQ(run({(dir / "seq").string(), "--json", "--worst", "2"}, out, err), kExitOk) << err;
  const auto j = nlohmann::json::parse(out);
  std::cout << "segment on a light 6 s sequence: " << j.dump() << "\n";
  const auto frames = j["frames"].get<std::size_t>();
  EXPECT_EQ(frames, 120u);  // 6 s at 20 Hz
  EXPECT_GE(j["valid_frames"].get<std::size_t>(), frames * 9 / 10);
  ASSERT_TRUE(j.contains("truth"));
  EXPECT_GE(j["truth"]["precision"].get<double>(), 0.9);
  EXPECT_GE(j["truth"]["recall"].get<double>(), 0.9);
  EXPECT_EQ(j["truth"]["worst_frames"].size(), 2u);
  // The default output file, loadable by the core.
  const auto written = points::readHumanPoints(dir / "seq" / "seq_human_points.json");
  EXPECT_EQ(written.size(), frames);
  EXPECT_EQ(j["out"].get<std::string>(), (dir / "seq" / "seq_human_points.json").string());

  // The annotator's edits in the project: frame 5 marked invalid, frame 6 loses its points
  // but two, frame 7 gains a point.
  ASSERT_TRUE(written[5].valid && written[6].valid && written[6].indices.size() > 2);
  {
    ProjectStore store(dir / "seq" / "seq.s4dproj");
    store.putFrameItem(annotation_kinds::kHumanPointEdit, 0, 5, R"({"invalid": true})");
    nlohmann::json removed(
        std::vector<std::uint32_t>(written[6].indices.begin() + 2, written[6].indices.end()));
    store.putFrameItem(annotation_kinds::kHumanPointEdit, 0, 6,
                       nlohmann::json({{"removed", removed}}).dump());
    store.putFrameItem(annotation_kinds::kHumanPointEdit, 0, 7, R"({"added": [[1, 2, 3]]})");
  }
  ASSERT_EQ(run({(dir / "seq").string(), "--json"}, out, err), kExitOk) << err;
  const auto edited = nlohmann::json::parse(out);
  EXPECT_EQ(edited["edited_frames"].get<int>(), 3);
  EXPECT_EQ(edited["valid_frames"].get<std::size_t>(), j["valid_frames"].get<std::size_t>() - 1);
  const auto after = points::readHumanPoints(dir / "seq" / "seq_human_points.json");
  EXPECT_FALSE(after[5].valid);
  EXPECT_EQ(after[5].reason, "marked invalid by the annotator");
  EXPECT_EQ(after[6].indices,
            std::vector<std::uint32_t>(written[6].indices.begin(), written[6].indices.begin() + 2));
  ASSERT_EQ(after[7].added.size(), 1u);
  EXPECT_EQ(after[7].indices, written[7].indices);
  // --no-edits gives the automatic result again.
  ASSERT_EQ(run({(dir / "seq").string(), "--json", "--no-edits"}, out, err), kExitOk) << err;
  EXPECT_EQ(nlohmann::json::parse(out)["edited_frames"].get<int>(), 0);
  EXPECT_TRUE(points::readHumanPoints(dir / "seq" / "seq_human_points.json")[5].valid);
  EXPECT_EQ(run({(dir / "seq").string(), "--project", (dir / "none.s4dproj").string()}, out, err),
            kExitBadInput);

  // Text output and --out, on a frame range.
  ASSERT_EQ(run({(dir / "seq").string(), "--out", (dir / "h.json").string(), "--first", "10",
                 "--last", "19"},
                out, err),
            kExitOk)
      << err;
  EXPECT_NE(out.find("10 frames"), std::string::npos) << out;
  EXPECT_NE(out.find("precision"), std::string::npos) << out;
  EXPECT_EQ(points::readHumanPoints(dir / "h.json").size(), 10u);
}

TEST(CmdSegment, BadInputAndUsage) {
  test::TempDir dir("cmdsegbad");
  std::string out, err;
  EXPECT_EQ(run({}, out, err), kExitUsage);
  EXPECT_EQ(run({(dir / "nowhere").string()}, out, err), kExitBadInput);
  // A folder without LiDAR frames.
  std::filesystem::create_directories(dir / "empty");
  EXPECT_EQ(run({(dir / "empty").string()}, out, err), kExitBadInput);
  EXPECT_NE(err.find("lidar"), std::string::npos) << err;
  EXPECT_EQ(run({(dir / "empty").string(), "--at", "1,2"}, out, err), kExitUsage);
  EXPECT_EQ(run({(dir / "empty").string(), "--crop-radius", "-1"}, out, err), kExitUsage);
  // Frames but no labels and no --at.
  std::filesystem::create_directories(dir / "bare" / "lidar_data" / "lidar_frames_rot");
  writeFileAtomic(dir / "bare" / "lidar_data" / "lidar_frames_rot" / "100_000.pcd", "not a pcd");
  EXPECT_EQ(run({(dir / "bare").string()}, out, err), kExitBadInput);
  EXPECT_NE(err.find("--at"), std::string::npos) << err;
  // With --at the broken frame is the problem, named.
  EXPECT_EQ(run({(dir / "bare").string(), "--at", "0,0,1"}, out, err), kExitBadInput);
  EXPECT_NE(err.find("100_000.pcd"), std::string::npos) << err;
}

}  // namespace
}  // namespace s4d::cli
