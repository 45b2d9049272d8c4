#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "cached_capture.h"
#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/sequence/sequence.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "test_support.h"

using namespace s4d;
namespace fs = std::filesystem;

namespace {

const StreamSummary& stream(const Sequence& s, const std::string& name) {
  for (const auto& x : s.summaries())
    if (x.name == name) return x;
  throw std::runtime_error("no stream " + name);
}

template <class F>
void expectNamedError(F f, const fs::path& file, const std::string& problem) {
  try {
    f();
    ADD_FAILURE() << "no error for " << file;
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Sequence, GeneratedSequenceOpensWithEveryStream) {
  test::TempDir dir("seq");
  synth::SynthOptions o = synth::lightSynthOptions(5.0);
  o.lidarBeams = 16;
  o.lidarColumns = 128;
  o.videoWidth = 160;
  o.videoHeight = 90;
  const auto summary = test::generateCaptureCached(o, dir / "seq001_synth");
  const auto seq = Sequence::open(summary.sequenceDir);
  EXPECT_EQ(seq->name(), "seq001_synth");
  ASSERT_EQ(seq->lidarFrameCount(), static_cast<std::size_t>(summary.lidarFrames));
  EXPECT_TRUE(std::is_sorted(seq->lidarTimes().begin(), seq->lidarTimes().end()));
  EXPECT_NEAR(seq->lidarTimes().front(), summary.lidarStartTime, 1e-3);
  EXPECT_EQ(seq->lidarTrajectory().size(), seq->lidarFrameCount());
  EXPECT_NEAR(stream(*seq, "lidar").rate, 20.0, 0.01);
  EXPECT_EQ(stream(*seq, "video").count, static_cast<std::size_t>(summary.videoFrames));
  EXPECT_EQ(stream(*seq, "mocap_bvh").count, static_cast<std::size_t>(summary.imuFrames));
  EXPECT_EQ(stream(*seq, "labels").count, seq->lidarFrameCount());
  EXPECT_EQ(stream(*seq, "detections_coco").count, static_cast<std::size_t>(summary.detections));
  for (const auto& s : seq->summaries())
    if (s.name != "labels_mask") {
      EXPECT_TRUE(s.present) << s.name;
      EXPECT_TRUE(s.problems.empty())
          << s.name << ": " << (s.problems.empty() ? "" : s.problems[0]);
    }
  // Frames load lazily and exactly once per cache residency.
  const auto f0 = seq->lidarFrame(0);
  EXPECT_GT(f0->size(), 100u);
  EXPECT_EQ(seq->lidarFrame(0).get(), f0.get());
  EXPECT_THROW(seq->lidarFrame(seq->lidarFrameCount()), InvalidArgument);
  // JSON summary carries the same numbers.
  const auto j = nlohmann::json::parse(seq->summaryJson());
  EXPECT_EQ(j["streams"]["lidar"]["count"], seq->lidarFrameCount());
  EXPECT_EQ(j["streams"]["video"]["present"], true);
}

TEST(Sequence, PartialFolderOpensAndSaysWhatIsMissing) {
  test::TempDir dir("partial");
  const fs::path root = dir / "seq007_real";
  fs::create_directories(root / "lidar_data" / "lidar_frames_rot");
  // Real Hesai frames, renamed the SLOPER4D way.
  const fs::path src = test::sharedTestData() / "lidar/pjlab_top_center_seq5";
  const char* names[] = {"2021-10-26-16-21-29-568", "2021-10-26-16-21-29-468",
                         "2021-10-26-16-21-29-668"};
  const char* stems[] = {"1635236489_568", "1635236489_468", "1635236489_668"};
  for (int i = 0; i < 3; ++i)
    fs::copy_file(src / (std::string(names[i]) + ".pcd"),
                  root / "lidar_data/lidar_frames_rot" / (std::string(stems[i]) + ".pcd"));
  std::ofstream(root / "lidar_data/lidar_frames_rot/notes.pcd") << "not a frame";
  const auto seq = Sequence::open(root);
  ASSERT_EQ(seq->lidarFrameCount(), 3u);
  EXPECT_DOUBLE_EQ(seq->lidarTimes()[0], 1635236489.468);
  EXPECT_DOUBLE_EQ(seq->lidarTimes()[2], 1635236489.668);
  EXPECT_EQ(seq->lidarFramePath(1).filename(), "1635236489_568.pcd");
  EXPECT_GT(seq->lidarFrame(0)->size(), 30000u);
  EXPECT_TRUE(seq->lidarFrame(0)->hasRing());
  EXPECT_FALSE(stream(*seq, "lidar").problems.empty());  // notes.pcd was skipped, and said so
  EXPECT_FALSE(stream(*seq, "video").present);
  EXPECT_FALSE(stream(*seq, "trajectory").present);
  bool notedVideo = false;
  for (const auto& n : seq->layout().notes)
    notedVideo = notedVideo || n.find("no video") != std::string::npos;
  EXPECT_TRUE(notedVideo);
  EXPECT_EQ(seq->layout().defaultProjectFile(), root / "seq007_real.s4dproj");
}

TEST(Sequence, BrokenFilesBecomeProblemsNotCrashes) {
  test::TempDir dir("broken");
  const fs::path root = dir / "seq009";
  fs::create_directories(root / "lidar_data/lidar_frames_rot");
  fs::create_directories(root / "rgb_data");
  std::ofstream(root / "lidar_data/lidar_trajectory.txt")
      << "0 1 2 3 0 0 0 1 100.0\n1 nan 2 3 0 0 0 1 100.05\n";
  std::ofstream(root / "rgb_data/seq009.MP4") << "this is not a video";
  std::ofstream(root / "seq009_labels.pkl") << "\x80\x04garbage";
  const auto seq = Sequence::open(root);
  const auto& traj = stream(*seq, "trajectory");
  ASSERT_FALSE(traj.problems.empty());
  EXPECT_NE(traj.problems[0].find("lidar_trajectory.txt"), std::string::npos);
  ASSERT_FALSE(stream(*seq, "video").problems.empty());
  EXPECT_NE(stream(*seq, "video").problems[0].find("seq009.MP4"), std::string::npos);
  ASSERT_FALSE(stream(*seq, "labels").problems.empty());
  EXPECT_NE(stream(*seq, "labels").problems[0].find("seq009_labels.pkl"), std::string::npos);
  EXPECT_FALSE(stream(*seq, "lidar").problems.empty());  // an empty frame folder is a problem
}

TEST(Sequence, NotAFolderIsAFormatErrorNamingIt) {
  try {
    Sequence::open("/nonexistent/seq");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/seq");
  }
}

// A FIFO or a folder where a file should be is read and refused by name, never waited on
// (opening a FIFO for reading blocks until a writer comes) and never reported as missing.
TEST(Sequence, FifosAndFoldersWhereFilesShouldBeAreNamedProblems) {
  test::TempDir dir("fifo");
  const fs::path root = dir / "seq010";
  fs::create_directories(root / "lidar_data/lidar_frames_rot");
  fs::create_directories(root / "rgb_data/seq010.MP4");  // a folder named like the video
  fs::create_directories(root / "seq010_labels.pkl");    // and one named like the labels
  const fs::path src = test::sharedTestData() / "lidar/pjlab_top_center_seq5";
  fs::copy_file(src / "2021-10-26-16-21-29-468.pcd",
                root / "lidar_data/lidar_frames_rot/1635236489_468.pcd");
  const fs::path fifoFrame = root / "lidar_data/lidar_frames_rot/1635236489_568.pcd";
  ASSERT_EQ(::mkfifo(fifoFrame.c_str(), 0600), 0);
  ASSERT_EQ(::mkfifo((root / "lidar_data/lidar_trajectory.txt").c_str(), 0600), 0);
  ASSERT_EQ(::mkfifo((root / "dataset_params.json").c_str(), 0600), 0);
  const auto seq = Sequence::open(root);
  const auto problemOf = [&](const std::string& name, const std::string& what) {
    const auto& s = stream(*seq, name);
    EXPECT_TRUE(s.present) << name;
    for (const auto& p : s.problems)
      if (p.find(what) != std::string::npos) return p;
    return std::string("no '" + what + "' problem in " + name);
  };
  EXPECT_NE(problemOf("trajectory", "is a FIFO").find("lidar_trajectory.txt"), std::string::npos);
  EXPECT_NE(problemOf("video", "is a directory").find("seq010.MP4"), std::string::npos);
  EXPECT_NE(problemOf("labels", "is a directory").find("seq010_labels.pkl"), std::string::npos);
  EXPECT_EQ(seq->layout().datasetParams, root / "dataset_params.json");
  // The FIFO frame is listed by its name and refused when read; the real one still loads.
  ASSERT_EQ(seq->lidarFrameCount(), 2u);
  EXPECT_GT(seq->lidarFrame(0)->size(), 30000u);
  expectNamedError([&] { seq->lidarFrame(1); }, fifoFrame, "is a FIFO");
  expectNamedError([&] { readFileBytes(root / "dataset_params.json"); },
                   root / "dataset_params.json", "is a FIFO, not a regular file");
  expectNamedError([&] { readFileBytes(root / "rgb_data"); }, root / "rgb_data", "is a directory");
}
