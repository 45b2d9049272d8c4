// Bad input to synchronizeSequence: missing files, NaNs, wrong shapes, truncated npz.
#include <filesystem>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "cached_capture.h"
#include "core/base/error.h"
#include "core/base/job.h"
#include "core/npz/npz.h"
#include "core/sync/sequence_sync.h"
#include "core/synth/generator.h"
#include "test_support.h"

namespace s4d::sync {
namespace {
namespace fs = std::filesystem;

class SequenceSyncErrors : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("syncerr");
    test::generateCaptureCached(synth::lightSynthOptions(6), dir_->path());
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path npz() { return dir_->path() / "mocap_data" / "seq001_synth_second.npz"; }
  // Replaces the mocap npz for one test and puts the original back afterwards.
  void SetUp() override {
    fs::copy_file(npz(), npz().string() + ".orig", fs::copy_options::overwrite_existing);
  }
  void TearDown() override { fs::rename(npz().string() + ".orig", npz()); }
  static test::TempDir* dir_;
};
test::TempDir* SequenceSyncErrors::dir_ = nullptr;

void expectFormatErrorNaming(const fs::path& seq, const fs::path& file, const std::string& what) {
  try {
    synchronizeSequence(seq);
    FAIL() << "no FormatError";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(file.filename().string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST_F(SequenceSyncErrors, ShortCaptureGivesOffsetsWithoutDrift) {
  const SequenceSync s = synchronizeSequence(dir_->path());
  ASSERT_TRUE(s.imu.fit) << s.imu.message;
  // Jumps 3.3 s apart cannot give a drift: it stays 0 and a note says why.
  EXPECT_EQ(s.imu.fit->clock.segments.front().model.drift, 0.0);
  EXPECT_FALSE(s.imu.fit->notes.empty());
  EXPECT_NEAR(s.imu.fit->clock.segments.front().model.offset, 1634710215.0 - 1.25, 0.015);
}

TEST_F(SequenceSyncErrors, NaNPoses) {
  std::vector<double> poses(10 * 72, 0.0), trans(10 * 3, 0.0);
  poses[5] = std::numeric_limits<double>::quiet_NaN();
  NpzWriter w(npz());
  w.add("poses", NpyArray::fromValues<double>({10, 72}, poses));
  w.add("trans", NpyArray::fromValues<double>({10, 3}, trans));
  w.close();
  expectFormatErrorNaming(dir_->path(), npz(), "poses");
}

TEST_F(SequenceSyncErrors, WrongShapeAndMissingArray) {
  {
    NpzWriter w(npz());
    w.add("poses", NpyArray::fromValues<double>({10, 69}, std::vector<double>(690, 0.0)));
    w.add("trans", NpyArray::fromValues<double>({10, 3}, std::vector<double>(30, 0.0)));
    w.close();
  }
  expectFormatErrorNaming(dir_->path(), npz(), "poses");
  {
    NpzWriter w(npz());
    w.add("poses", NpyArray::fromValues<double>({10, 72}, std::vector<double>(720, 0.0)));
    w.close();
  }
  expectFormatErrorNaming(dir_->path(), npz(), "trans");
}

TEST_F(SequenceSyncErrors, TruncatedNpz) {
  const auto size = fs::file_size(npz());
  fs::resize_file(npz(), size / 2);
  EXPECT_THROW(synchronizeSequence(dir_->path()), FormatError);
}

TEST_F(SequenceSyncErrors, NoJumpsInTheImuIsAMessageNotAnIdentity) {
  NpzWriter w(npz());
  w.add("poses", NpyArray::fromValues<double>({200, 72}, std::vector<double>(200 * 72, 0.0)));
  w.add("trans", NpyArray::fromValues<double>({200, 3}, std::vector<double>(600, 0.0)));
  w.close();
  const SequenceSync s = synchronizeSequence(dir_->path());
  EXPECT_TRUE(s.imu.peaks.empty());
  EXPECT_FALSE(s.imu.fit);
  EXPECT_NE(s.imu.message.find("no peaks"), std::string::npos) << s.imu.message;
}

TEST_F(SequenceSyncErrors, PeaksThatCannotBeMatchedGiveAMessageNotAModel) {
  // The light capture's LiDAR jumps are 1.05 s apart; video peaks 4.7 and 3.1 s apart match
  // no spacing: one pair would fit at any shift.
  SequenceSyncOptions o;
  o.lidarPeaks = {1634710216.1, 1634710217.15};
  o.videoPeaks = {0.2, 4.9, 8.0};
  const SequenceSync s = synchronizeSequence(dir_->path(), o);
  EXPECT_FALSE(s.video.fit);
  EXPECT_TRUE(s.video.match.pairs.empty());
  EXPECT_NE(s.video.message.find("none of the 3 peaks' spacings matches the 2 LiDAR peaks'"),
            std::string::npos)
      << s.video.message;
  // One video peak against one LiDAR peak is an offset (nothing to contradict it).
  o.lidarPeaks = {1634710216.1};
  o.videoPeaks = {0.2};
  const SequenceSync one = synchronizeSequence(dir_->path(), o);
  ASSERT_TRUE(one.video.fit) << one.video.message;
  EXPECT_NEAR(one.video.fit->clock.segments.front().model.offset, 1634710216.1 - 0.2, 1e-9);
  // No LiDAR peak at all is refused naming the folder.
  o.lidarPeaks.clear();
  o.lidar.minProminence = 50;  // nothing in the LiDAR stream rises that far
  try {
    synchronizeSequence(dir_->path(), o);
    FAIL() << "no InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("no jump found in the LiDAR stream"), std::string::npos)
        << e.what();
  }
}

// Bad input naming the folder; a folder or FIFO named like the labels is named itself (sync
// finds the parts as every command does, sequence_layout.h).
TEST(SequenceSync, FolderWithoutLabelsAndLabelsThatAreNoFile) {
  test::TempDir empty("syncempty");
  try {
    synchronizeSequence(empty.path());
    ADD_FAILURE() << "no error";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.file(), empty.path().string());
  }
  std::filesystem::create_directory(empty.path() / "seq_labels.pkl");
  try {
    synchronizeSequence(empty.path());
    ADD_FAILURE() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("seq_labels.pkl"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace s4d::sync
