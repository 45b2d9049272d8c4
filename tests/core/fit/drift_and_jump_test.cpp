// The two causes of the demo's poor tail (frames 200..319: stairs, then jumps on a
// platform, with only the legs in the scan and the IMU 0.12 m off): a jump's apex taken
// for a standing foot (contact pulled the body down in mid-air), and a start at the IMU
// translation that leaves the legs' points on the wrong leg.
#include <gtest/gtest.h>

#include <cstdio>

#include "core/eval/joint_metrics.h"
#include "core/fit/fit_input.h"
#include "core/fit/frame_geometry.h"
#include "core/fit/points_init.h"
#include "core/fit/segment_fitter.h"
#include "core/npz/npz.h"
#include "core/synth/generator.h"
#include "fit_test_helpers.h"
#include "cached_capture.h"
#include "test_support.h"

namespace s4d::fit {
namespace {
namespace fs = std::filesystem;
using testing::walkingInput;

// Standing, then a ballistic jump (flight 0.45 s), then standing again.
FitInput jumpingInput() {
  FitInput in = walkingInput(30, 0.0, 0.05);
  const double takeOff = 0.5, flight = 0.45, g = 9.81;
  for (auto& f : in.frames) {
    const double t = f.time - takeOff;
    if (t > 0 && t < flight) f.imuTrans.z() += 0.5 * g * t * (flight - t);
  }
  return in;
}

TEST(FootStability, ApexOfAJumpIsNotAStandingFoot) {
  const FitInput in = jumpingInput();
  NullJobContext job;
  const BodyGeometry g = computeBodyGeometry(in, 0, 29, FitOptions{}, job);
  // Frames 10..19 are in the air (t = 0.5..0.95 s); the apex is at t = 0.725 s, between
  // frames 14 and 15, where a central difference reads almost zero speed.
  for (int i = 11; i <= 18; ++i)
    for (int s = 0; s < 4; ++s) EXPECT_FALSE(g.frames[i].footStable[s]) << i << " " << s;
  for (int i : {0, 5, 8, 22, 25, 29})
    for (int s = 0; s < 4; ++s) EXPECT_TRUE(g.frames[i].footStable[s]) << i << " " << s;
}

TEST(PointsInit, MeasuresAHorizontalOffsetFromTheVisibleBand) {
  // The IMU 0.15 m off sideways; the points only below 0.6 m (the scan cuts the body).
  FitInput in = walkingInput(20, 1.0, 0.008);
  for (auto& f : in.frames) {
    f.imuTrans += Eigen::Vector3d(0.05, 0.15, 0.0);
    std::vector<Eigen::Vector3d> low;
    for (const auto& p : f.humanPoints)
      if (p.z() < 0.6) low.push_back(p);
    f.humanPoints = std::move(low);
  }
  in.frames[7].humanPoints.resize(3);  // too few: takes its neighbours' value
  NullJobContext job;
  const BodyGeometry g = computeBodyGeometry(in, 0, 19, FitOptions{}, job);
  const auto offsets = pointsInitOffsets(in, g, 0);
  ASSERT_EQ(offsets.size(), 20u);
  for (const auto& d : offsets) {
    EXPECT_NEAR(d.x(), -0.05, 0.02);
    EXPECT_NEAR(d.y(), -0.15, 0.02);
    EXPECT_EQ(d.z(), 0.0);
  }
  // No points anywhere: no offset.
  for (auto& f : in.frames) f.humanPoints.clear();
  const BodyGeometry empty = computeBodyGeometry(in, 0, 19, FitOptions{}, job);
  for (const auto& d : pointsInitOffsets(in, empty, 0)) EXPECT_EQ(d.norm(), 0.0);
}

SmplMotion readTruth(const fs::path& seq) {
  const NpzReader npz(seq / "ground_truth" / "smpl_gt.npz");
  const auto poses = npz.read("poses").toDoubles(), trans = npz.read("trans").toDoubles();
  SmplMotion m;
  m.poses.resize(trans.size() / 3);
  m.trans.resize(trans.size() / 3);
  for (std::size_t i = 0; i < m.trans.size(); ++i) {
    for (int k = 0; k < 72; ++k) m.poses[i][k] = poses[i * 72 + k];
    m.trans[i] = Eigen::Vector3d(trans[3 * i], trans[3 * i + 1], trans[3 * i + 2]);
  }
  return m;
}

// The demo's script in light form (16 s, seed 1: stairs from 9.6 s, then jumps on a
// platform where the tilted LiDAR sees only the legs, the IMU about 0.1 m off). Its tail
// is fitted as one segment, as the sequence fitter does (frames 180..319).
class DemoTailFit : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("fittail");
    test::generateCaptureCached(synth::lightSynthOptions(16), dir_->path());
    NullJobContext job;
    input_ = new FitInput(loadFitInput(dir_->path(), {}, job));
    truth_ = new SmplMotion(readTruth(dir_->path()));
    truth_->betas = input_->betas;
  }
  static void TearDownTestSuite() {
    delete input_;
    delete truth_;
    delete dir_;
    dir_ = nullptr;
  }
  static constexpr int kFirst = 180, kLast = 319;
  // G-MPJPE (mm) of the IMU and of the fit over [from, to].
  static std::pair<double, double> errors(const FitResult& fit, int from, int to) {
    SmplMotion imu, fitted, truth;
    imu.betas = fitted.betas = truth.betas = input_->betas;
    for (int i = from; i <= to; ++i) {
      imu.poses.push_back(input_->frames[i].imuPose);
      imu.trans.push_back(input_->frames[i].imuTrans);
      fitted.poses.push_back(fit.poses[i - kFirst]);
      fitted.trans.push_back(fit.trans[i - kFirst]);
      truth.poses.push_back(truth_->poses[i]);
      truth.trans.push_back(truth_->trans[i]);
    }
    const double a = eval::compareMotions(*input_->model, imu, truth, false).meanGlobalMpjpe;
    const double b = eval::compareMotions(*input_->model, fitted, truth, false).meanGlobalMpjpe;
    std::printf("frames %d..%d: IMU %.1f fit %.1f mm\n", from, to, a, b);
    return {a, b};
  }
  static test::TempDir* dir_;
  static FitInput* input_;
  static SmplMotion* truth_;
};
test::TempDir* DemoTailFit::dir_ = nullptr;
FitInput* DemoTailFit::input_ = nullptr;
SmplMotion* DemoTailFit::truth_ = nullptr;

TEST_F(DemoTailFit, StairsAndPlatformJumpsAtMostHalfTheImuError) {
  NullJobContext job;
  ASSERT_EQ(input_->frames.size(), 320u);
  const FitResult fit = fitSegment(*input_, kFirst, kLast, FitOptions{}, job);
  for (const auto& [from, to] : {std::pair{200, 259}, std::pair{260, 319}}) {
    const auto [imu, fitted] = errors(fit, from, to);
    EXPECT_LE(fitted, 0.5 * imu);
  }
  // The failure this guards against: started at the IMU translation, the platform jumps
  // (legs only in the scan) stay near the IMU's error.
  FitOptions fromImu;
  fromImu.initFromPoints = 0;
  const FitResult old = fitSegment(*input_, kFirst, kLast, fromImu, job);
  const auto [imu, fitted] = errors(old, 280, 319);
  EXPECT_GT(fitted, 0.5 * imu);
}

}  // namespace
}  // namespace s4d::fit
