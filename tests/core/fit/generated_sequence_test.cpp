#include <gtest/gtest.h>

#include <iostream>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "cached_capture.h"
#include "core/base/error.h"
#include "core/body/body_parts.h"
#include "core/body/lbs.h"
#include "core/eval/joint_metrics.h"
#include "core/fit/fit_input.h"
#include "core/fit/foot_metrics.h"
#include "core/fit/frame_geometry.h"
#include "core/fit/icp_baseline.h"
#include "core/fit/map_floor.h"
#include "core/fit/mesh_floor.h"
#include "core/fit/sequence_fitter.h"
#include "core/npz/npz.h"
#include "core/pointcloud/ply.h"
#include "core/synth/generator.h"
#include "fit_test_helpers.h"
#include "test_support.h"

namespace s4d::fit {
namespace {
namespace fs = std::filesystem;

SmplMotion truthMotion(const fs::path& seq) {
  const NpzReader npz(seq / "ground_truth" / "smpl_gt.npz");
  const auto poses = npz.read("poses").toDoubles();
  const auto trans = npz.read("trans").toDoubles();
  SmplMotion m;
  const std::size_t n = trans.size() / 3;
  m.poses.resize(n);
  m.trans.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 72; ++k) m.poses[i][k] = poses[i * 72 + k];
    m.trans[i] = Eigen::Vector3d(trans[3 * i], trans[3 * i + 1], trans[3 * i + 2]);
  }
  const auto betas = npz.read("betas").toDoubles();
  for (int k = 0; k < 10; ++k) m.betas[k] = betas[k];
  return m;
}

SmplMotion motionOf(const FitInput& in, const std::vector<SmplPose>& poses,
                    const std::vector<Eigen::Vector3d>& trans) {
  SmplMotion m;
  m.poses = poses;
  m.trans = trans;
  m.betas = in.betas;
  for (const auto& f : in.frames) m.times.push_back(f.time);
  return m;
}

using testing::VerticalDepth;

struct Figures {
  double imu = 0, fit = 0, icp = 0, fitSeconds = 0, icpSeconds = 0;
  FootMetrics imuFeet, fitFeet, truthFeet;
};

// G-MPJPE (mm) of the IMU motion, the fit and the ICP baseline on one generated sequence.
Figures measure(const fs::path& seq, const FitOptions& options) {
  NullJobContext job;
  const FitInput in = loadFitInput(seq, {}, job);
  const int n = static_cast<int>(in.frames.size());
  SmplMotion truth = truthMotion(seq);
  EXPECT_EQ(truth.size(), in.frames.size());
  std::vector<SmplPose> imuPoses;
  std::vector<Eigen::Vector3d> imuTrans;
  for (const auto& f : in.frames) imuPoses.push_back(f.imuPose), imuTrans.push_back(f.imuTrans);
  const SequenceFitResult fit = fitSequence(in, 0, n - 1, options, job);
  const FitResult icp = icpBaseline(in, 0, n - 1, options, job);
  Figures fig;
  const auto g = [&](const std::vector<SmplPose>& p, const std::vector<Eigen::Vector3d>& t) {
    return eval::compareMotions(*in.model, motionOf(in, p, t), truth, false).meanGlobalMpjpe;
  };
  fig.imu = g(imuPoses, imuTrans);
  fig.fit = g(fit.poses, fit.trans);
  fig.icp = g(icp.poses, icp.trans);
  fig.fitSeconds = fit.seconds;
  fig.icpSeconds = icp.seconds;
  // Foot metrics on the generator's scene mesh (exact floor); the truth says which soles
  // are planted. The scene-map floor (what a real capture has) is printed beside them.
  {
    SmplMotion t = truth;
    t.times = motionOf(in, imuPoses, imuTrans).times;
    const MeshFloor floor(readPlyMesh(seq / "ground_truth" / "scene_mesh.ply"));
    fig.imuFeet = footMetrics(*in.model, motionOf(in, imuPoses, imuTrans), floor, {}, &t);
    fig.fitFeet = footMetrics(*in.model, motionOf(in, fit.poses, fit.trans), floor, {}, &t);
    fig.truthFeet = footMetrics(*in.model, t, floor, {}, &t);
    const VerticalDepth vertical(floor);
    const auto old = [&](const SmplMotion& m) {
      return 1000 * footMetrics(*in.model, m, vertical, {}, &t).penetrationMean;
    };
    std::printf("  straight-down penetration mm (old metric): IMU %.1f fit %.1f truth %.1f\n",
                old(motionOf(in, imuPoses, imuTrans)), old(motionOf(in, fit.poses, fit.trans)),
                old(t));
    if (in.scene) {
      const MapFloor map(in.scene->points());
      const auto pen = [&](const SmplMotion& m) {
        return 1000 * footMetrics(*in.model, m, map, {}, &t).penetrationMean;
      };
      std::printf("  map-floor penetration mm: IMU %.1f fit %.1f truth %.1f\n",
                  pen(motionOf(in, imuPoses, imuTrans)), pen(motionOf(in, fit.poses, fit.trans)),
                  pen(t));
    }
  }
  const auto feet = [](const char* name, const FootMetrics& m) {
    std::printf(
        "  %-5s skating %.3f m/s (%.1f mm/frame, %.0f%% sliding, %d pairs) | penetration "
        "%.1f mm mean, %.1f max, %.0f%% frames > 2 cm\n",
        name, m.skatingSpeed, 1000 * m.skatingPerFrame, 100 * m.slidingFraction, m.contactPairs,
        1000 * m.penetrationMean, 1000 * m.penetrationMax, 100 * m.penetratingFraction);
  };
  // S4D_FIT_DEPTHS=MM: the frames where the fit sinks a foot deeper than MM into the scene
  // (mesh), with the IMU's and the truth's depth, the fit's height error and the stable marks.
  if (const char* env = std::getenv("S4D_FIT_DEPTHS")) {
    const double threshold = std::atof(env);
    const MeshFloor floor(readPlyMesh(seq / "ground_truth" / "scene_mesh.ply"));
    const auto depth = [&](const SmplPose& p, const Eigen::Vector3d& t) {
      SmplMotion one;
      one.betas = in.betas;
      one.poses = {p};
      one.trans = {t};
      one.times = {0.0};
      return 1000 * footMetrics(*in.model, one, floor).penetrationMax;
    };
    const BodyGeometry g = computeBodyGeometry(in, 0, n - 1, options, job);
    double sumFit = 0, sumDeeper = 0, sumStable = 0, sumDz = 0;
    for (int i = 0; i < n; ++i) {
      const double d = depth(fit.poses[i], fit.trans[i]), di = depth(imuPoses[i], imuTrans[i]);
      const auto& st = g.frames[i].footStable;
      const bool stable = st[0] || st[1] || st[2] || st[3];
      sumFit += d;
      sumDeeper += d > di ? d - di : 0;
      sumStable += stable ? d : 0;
      sumDz += fit.trans[i].z() - truth.trans[i].z();
      if (d > threshold)
        std::printf(
            "  frame %d: fit %.1f mm deep, IMU %.1f, truth %.1f; fit - truth (%.3f %.3f %.3f) m; "
            "stable %d%d%d%d\n",
            i, d, di, depth(truth.poses[i], truth.trans[i]), fit.trans[i].x() - truth.trans[i].x(),
            fit.trans[i].y() - truth.trans[i].y(), fit.trans[i].z() - truth.trans[i].z(), st[0],
            st[1], st[2], st[3]);
    }
    std::printf(
        "  depth sums: fit %.1f mm/frame, of it %.1f deeper than the IMU, %.1f on frames with a "
        "stable sole; fit - truth z %.1f mm mean\n",
        sumFit / n, sumDeeper / n, sumStable / n, 1000 * sumDz / n);
  }
  // Vertical jitter of the pelvis (RMS second difference, mm per frame squared): the lift of
  // sunk feet (floor_lift.h) moves frames up one by one and must not shake the motion.
  const auto jitter = [](const std::vector<Eigen::Vector3d>& t) {
    double sum = 0;
    for (std::size_t i = 2; i < t.size(); ++i) {
      const double a = t[i].z() - 2 * t[i - 1].z() + t[i - 2].z();
      sum += a * a;
    }
    return t.size() > 2 ? 1000 * std::sqrt(sum / double(t.size() - 2)) : 0.0;
  };
  std::printf("  pelvis z jitter mm/frame^2: IMU %.2f fit %.2f truth %.2f\n", jitter(imuTrans),
              jitter(fit.trans), jitter(truth.trans));
  std::printf("G-MPJPE mm: IMU %.1f  fit %.1f  ICP %.1f | fit %.2f s, ICP %.2f s\n", fig.imu,
              fig.fit, fig.icp, fig.fitSeconds, fig.icpSeconds);
  feet("IMU", fig.imuFeet);
  feet("fit", fig.fitFeet);
  feet("truth", fig.truthFeet);
  return fig;
}

// The options under test: defaults, or a preset named by S4D_FIT_PRESET (for tuning by hand).
FitOptions testOptions() {
  const char* preset = std::getenv("S4D_FIT_PRESET");
  return preset ? readFitPreset(preset) : FitOptions{};
}

class GeneratedFit : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("fitgen");
    test::generateCaptureCached(synth::lightSynthOptions(6), dir_->path());
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static const fs::path& seq() { return dir_->path(); }
  // The fit and the ICP baseline of the 120 frames, once per test binary (the slow part).
  static const Figures& figures() {
    static const Figures f = measure(seq(), testOptions());
    return f;
  }
  static test::TempDir* dir_;
};
test::TempDir* GeneratedFit::dir_ = nullptr;

TEST_F(GeneratedFit, LoaderReadsLabelsAndSceneMap) {
  NullJobContext job;
  const FitInput in = loadFitInput(seq(), {}, job);
  EXPECT_EQ(in.frames.size(), 120u);
  ASSERT_TRUE(in.scene);
  EXPECT_GT(in.scene->size(), 500u);  // the 6 s script stays on one spot
  std::size_t withPoints = 0;
  for (const auto& f : in.frames) withPoints += f.humanPoints.size() > 5;
  EXPECT_GT(withPoints, 100u);
  EXPECT_NEAR(in.frames[1].time - in.frames[0].time, 0.05, 1e-6);
}

TEST_F(GeneratedFit, JointFitHalvesImuErrorAndBeatsIcp) {
  const Figures& f = figures();
  EXPECT_LE(f.fit, 0.5 * f.imu);
  EXPECT_LT(f.fit, f.icp);
  // The 5 s per 100 frames budget is measured by bench_fit, never asserted here (timings in
  // ctest fail on a loaded machine and prove nothing on an idle one).
  std::cout << "120 frames fitted in " << f.fitSeconds << " s (ICP " << f.icpSeconds << " s)\n";
}

// The contact-based metrics read about zero on the true motion and see the IMU's foot
// jitter (about 0.2 m/s on planted soles); the fit's no-slip term on the feet marked stable
// over a window (stable_feet.h) cuts that skating and the fit sinks no foot deeper than the
// IMU motion does.
TEST_F(GeneratedFit, FitReducesFootSkatingAndPenetration) {
  const Figures& f = figures();
  ASSERT_GT(f.truthFeet.contactPairs, 50);
  EXPECT_LT(f.truthFeet.skatingSpeed, 0.05);
  EXPECT_EQ(f.truthFeet.slidingFraction, 0.0);
  EXPECT_LT(f.truthFeet.penetrationMean, 0.001);
  EXPECT_GT(f.imuFeet.skatingSpeed, 3 * f.truthFeet.skatingSpeed);
  EXPECT_LT(f.fitFeet.skatingSpeed, 0.5 * f.imuFeet.skatingSpeed);
  EXPECT_LT(f.fitFeet.slidingFraction, 0.5 * f.imuFeet.slidingFraction);
  EXPECT_LT(f.fitFeet.penetrationMean, 0.75 * f.imuFeet.penetrationMean);
  EXPECT_LT(f.fitFeet.penetrationMax, 0.05);
}

TEST_F(GeneratedFit, SegmentsJoinWithoutSteps) {
  NullJobContext job;
  const FitInput in = loadFitInput(seq(), {}, job);
  FitOptions o;
  o.segmentFrames = 40;
  o.overlapFrames = 8;
  const SequenceFitResult r = fitSequence(in, 0, 119, o, job);
  ASSERT_GE(r.segments.size(), 3u);
  // The largest frame-to-frame step of the joined motion stays near walking speed.
  double maxStep = 0;
  for (std::size_t i = 1; i < r.trans.size(); ++i)
    maxStep = std::max(maxStep, (r.trans[i] - r.trans[i - 1]).norm());
  EXPECT_LT(maxStep, 0.15);
}

TEST_F(GeneratedFit, CancelledSequenceFitThrows) {
  NullJobContext plain;
  const FitInput in = loadFitInput(seq(), {}, plain);
  CancellableJobContext job;
  job.cancel();
  EXPECT_THROW(fitSequence(in, 0, 119, FitOptions{}, job), Cancelled);
}

TEST(FitInputLoader, MissingOrBrokenLabelsNameTheFile) {
  test::TempDir dir("fitbad");
  NullJobContext job;
  EXPECT_THROW(loadFitInput(dir.path(), {}, job), FormatError);
  {
    std::FILE* f = std::fopen((dir / "seqx_labels.pkl").c_str(), "wb");
    std::fputs("\x80\x04garbage", f);
    std::fclose(f);
  }
  try {
    loadFitInput(dir.path(), {}, job);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("seqx_labels.pkl"), std::string::npos) << e.what();
  }
}

// Accuracy on several seeds (run by hand: --gtest_also_run_disabled_tests). S4D_FIT_KEEP=DIR
// keeps the generated sequences in DIR/seed<N> and reuses them on the next run (for tuning);
// S4D_FIT_SEEDS=2 runs that seed only.
TEST(GeneratedFitSeeds, DISABLED_ThreeSeeds) {
  const char* keep = std::getenv("S4D_FIT_KEEP");
  const char* only = std::getenv("S4D_FIT_SEEDS");
  for (const std::uint64_t seed : {1, 2, 3}) {
    if (only && std::to_string(seed) != only) continue;
    test::TempDir tmp("fitseed");
    const fs::path dir = keep ? fs::path(keep) / ("seed" + std::to_string(seed)) : tmp.path();
    if (!fs::exists(dir / "ground_truth" / "smpl_gt.npz")) {
      synth::SynthOptions o = synth::lightSynthOptions(
          std::getenv("S4D_FIT_SECONDS") ? std::atof(std::getenv("S4D_FIT_SECONDS")) : 10.0);
      o.seed = seed;
      NullJobContext job;
      synth::generateCapture(o, dir, job);
    }
    std::printf("seed %d:\n", static_cast<int>(seed));
    const Figures f = measure(dir, testOptions());
    EXPECT_LE(f.fit, 0.5 * f.imu);
    EXPECT_LT(f.fit, f.icp);
  }
}

// The G-MPJPE and foot figures of measure() on any generated sequence (run by hand:
// S4D_FIT_SEQ=DIR --gtest_also_run_disabled_tests).
TEST(GeneratedFitSeeds, DISABLED_MeasureSequence) {
  const char* dir = std::getenv("S4D_FIT_SEQ");
  if (!dir) GTEST_SKIP() << "S4D_FIT_SEQ not set";
  measure(dir, testOptions());
}

// Per-block G-MPJPE (mm) of the IMU motion and the fit on any sequence with ground truth
// (run by hand: S4D_FIT_SEQ=DIR [S4D_FIT_PRESET=FILE] --gtest_also_run_disabled_tests).
TEST(GeneratedFitSeeds, DISABLED_MeasureSequenceByBlock) {
  const char* dir = std::getenv("S4D_FIT_SEQ");
  if (!dir) GTEST_SKIP() << "S4D_FIT_SEQ not set";
  NullJobContext job;
  FitInput in = loadFitInput(dir, {}, job);
  const int n = static_cast<int>(in.frames.size());
  const SmplMotion truth = truthMotion(dir);
  if (std::getenv("S4D_FIT_FROM_TRUTH"))  // the fit started at the truth: does it stay?
    for (int i = 0; i < n; ++i)
      in.frames[i].imuPose = truth.poses[i], in.frames[i].imuTrans = truth.trans[i];
  std::vector<SmplPose> imuPoses;
  std::vector<Eigen::Vector3d> imuTrans;
  for (const auto& f : in.frames) imuPoses.push_back(f.imuPose), imuTrans.push_back(f.imuTrans);
  const SequenceFitResult fit = fitSequence(in, 0, n - 1, testOptions(), job);
  const auto imu = eval::compareMotions(*in.model, motionOf(in, imuPoses, imuTrans), truth, false);
  const auto fitted =
      eval::compareMotions(*in.model, motionOf(in, fit.poses, fit.trans), truth, false);
  const int block = 100;
  for (int b = 0; b < n; b += block) {
    double a = 0, c = 0;
    const int e = std::min(n, b + block);
    for (int i = b; i < e; ++i) a += imu.globalMpjpe[i], c += fitted.globalMpjpe[i];
    std::printf("frames %d..%d: IMU %.1f fit %.1f mm\n", b, e - 1, a / (e - b), c / (e - b));
  }
  for (int i = 0; i < n; i += 5)
    std::printf("  %3d points %4zu IMU %6.1f fit %6.1f\n", i, in.frames[i].humanPoints.size(),
                imu.globalMpjpe[i], fitted.globalMpjpe[i]);
  std::printf("whole: IMU %.1f fit %.1f mm, %.1f s\n", imu.meanGlobalMpjpe, fitted.meanGlobalMpjpe,
              fit.seconds);
}

// How well the stable-foot marks of the fit (from the IMU motion) find the truth's planted
// soles (lowest vertex within 5 cm of the mesh floor, moving under 0.1 m/s, as footMetrics
// counts contact): precision and recall per sequence (run by hand: S4D_FIT_SEQ=DIR
// [S4D_FIT_PRESET=FILE] --gtest_also_run_disabled_tests).
TEST(GeneratedFitSeeds, DISABLED_StableFootMarks) {
  const char* dir = std::getenv("S4D_FIT_SEQ");
  if (!dir) GTEST_SKIP() << "S4D_FIT_SEQ not set";
  NullJobContext job;
  const FitInput in = loadFitInput(dir, {}, job);
  const int n = static_cast<int>(in.frames.size());
  SmplMotion truth = truthMotion(dir);
  const MeshFloor floor(readPlyMesh(fs::path(dir) / "ground_truth" / "scene_mesh.ply"));
  const FootVertexSets feet = findFootVertices(*in.model);
  const std::array<const std::vector<int>*, 4> sets = {&feet.leftHeel, &feet.leftToe,
                                                       &feet.rightHeel, &feet.rightToe};
  std::vector<std::array<Eigen::Vector3d, 4>> centre(n);
  std::vector<std::array<double, 4>> low(n);
  truth.times.clear();
  for (const auto& f : in.frames) truth.times.push_back(f.time);
  forEachBodyFrame(*in.model, truth, LbsOptions{},
                   [&](std::size_t i, const JointMatrix&, const VertexMatrix& v) {
                     for (int s = 0; s < 4; ++s) {
                       Eigen::Vector3d c = Eigen::Vector3d::Zero();
                       double lowest = 1e9;
                       for (const int id : *sets[s]) {
                         const Eigen::Vector3d p = v.row(id).transpose();
                         c += p;
                         if (const auto z = floor.at(p)) lowest = std::min(lowest, p.z() - *z);
                       }
                       centre[i][s] = c / double(sets[s]->size());
                       low[i][s] = lowest;
                     }
                   });
  std::vector<std::array<bool, 4>> planted(n);
  for (int i = 0; i + 1 < n; ++i)
    for (int s = 0; s < 4; ++s) {
      const Eigen::Vector3d d = centre[i + 1][s] - centre[i][s];
      const double dt = in.frames[i + 1].time - in.frames[i].time;
      if (low[i][s] <= 0.05 && low[i + 1][s] <= 0.05 && std::hypot(d.x(), d.y()) / dt < 0.1)
        planted[i][s] = planted[i + 1][s] = true;
    }
  const BodyGeometry g = computeBodyGeometry(in, 0, n - 1, testOptions(), job);
  int truePos = 0, marked = 0, real = 0;
  for (int i = 0; i < n; ++i)
    for (int s = 0; s < 4; ++s) {
      marked += g.frames[i].footStable[s];
      real += planted[i][s];
      truePos += g.frames[i].footStable[s] && planted[i][s];
    }
  std::printf("stable marks: %d marked, %d planted in the truth, precision %.2f recall %.2f\n",
              marked, real, marked ? double(truePos) / marked : 0.0,
              real ? double(truePos) / real : 0.0);
}

}  // namespace
}  // namespace s4d::fit
