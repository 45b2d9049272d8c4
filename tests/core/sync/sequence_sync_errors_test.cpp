// Bad input to synchronizeSequence: missing files, NaNs, wrong shapes, truncated npz.
#include <filesystem>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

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
    NullJobContext job;
    synth::generateCapture(synth::lightSynthOptions(6), dir_->path(), job);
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

TEST(SequenceSync, FolderWithoutLabels) {
  test::TempDir empty("syncempty");
  EXPECT_THROW(synchronizeSequence(empty.path()), InvalidArgument);
}

}  // namespace
}  // namespace s4d::sync
