// Per-frame camera extrinsic refinement on a generated sequence: the calibrated lidar2cam is
// perturbed (1 degree, 3 cm); with the true body and the generator's true 2D keypoints and
// boxes (ground_truth/video_truth.npz) the refinement brings the reprojection back.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <random>

#include "core/base/error.h"
#include "core/body/lbs.h"
#include "core/body/procedural_body.h"
#include "core/fit/camera_refinement.h"
#include "core/labels/labels.h"
#include "core/npz/npz.h"
#include "core/sequence/sequence_layout.h"
#include "core/synth/generator.h"
#include "cached_capture.h"
#include "test_support.h"

namespace s4d::fit {
namespace {
namespace fs = std::filesystem;

struct Truth {
  CameraIntrinsics camera;
  std::vector<Eigen::Isometry3d> camPose;  // per video frame
  std::vector<CameraFrameObservation> frames;
};

Truth loadTruth(const fs::path& seq) {
  Truth t;
  t.camera = labels::readLabels(discoverSequence(seq).labels).rgbInfo->camera;
  if (t.camera.width <= 0) t.camera.width = 1920, t.camera.height = 1080;
  const NpzReader video(seq / "ground_truth/video_truth.npz");
  const auto cams = video.read("cam_pose").toDoubles(), joints = video.read("joints").toDoubles();
  const auto boxes = video.read("boxes").toDoubles(), kps = video.read("keypoints").toDoubles();
  const NpzReader gt(seq / "ground_truth/smpl_gt.npz");
  const auto poses = gt.read("poses").toDoubles(), trans = gt.read("trans").toDoubles();
  const auto gtJoints = gt.read("joints").toDoubles(), b = gt.read("betas").toDoubles();
  std::array<double, 10> betas{};
  std::copy(b.begin(), b.begin() + 10, betas.begin());
  const BodyModel model = makeProceduralBodyModel();
  const ShapedBody shaped = shapeBody(model, betas);
  const std::size_t m = cams.size() / 16, n = trans.size() / 3;
  for (std::size_t j = 0; j < m; ++j) {
    CameraFrameObservation f;
    Eigen::Matrix4d pose;
    for (int a = 0; a < 4; ++a)
      for (int c = 0; c < 4; ++c) pose(a, c) = cams[16 * j + 4 * a + c];
    t.camPose.emplace_back(pose);
    f.worldToCamera = t.camPose.back();
    for (int k = 0; k < 24; ++k)
      f.joints[k] = Eigen::Vector3d(joints[72 * j + 3 * k], joints[72 * j + 3 * k + 1],
                                    joints[72 * j + 3 * k + 2]);
    if (std::isfinite(boxes[4 * j])) {
      f.box = Box2d{boxes[4 * j], boxes[4 * j + 1], boxes[4 * j + 2], boxes[4 * j + 3]};
      CocoSkeleton s{};
      for (int k = 0; k < 17; ++k)
        s[k] = {kps[51 * j + 3 * k], kps[51 * j + 3 * k + 1], kps[51 * j + 3 * k + 2]};
      f.keypoints = s;
    }
    // The mesh of the LiDAR frame whose true joints are nearest, moved onto this pelvis.
    std::size_t best = 0;
    double bestD = 1e18;
    for (std::size_t i = 0; i < n; ++i) {
      double d = 0;
      for (int k = 0; k < 24; ++k)
        d += (Eigen::Vector3d(gtJoints[72 * i + 3 * k], gtJoints[72 * i + 3 * k + 1],
                              gtJoints[72 * i + 3 * k + 2]) -
              f.joints[k])
                 .squaredNorm();
      if (d < bestD) bestD = d, best = i;
    }
    SmplPose p;
    std::copy(poses.begin() + 72 * best, poses.begin() + 72 * best + 72, p.begin());
    const BodyFrame body = evaluateFrame(
        model, shaped, p,
        Eigen::Vector3d(trans[3 * best], trans[3 * best + 1], trans[3 * best + 2]), true);
    const Eigen::Vector3d shift = f.joints[0] - body.joints.row(0).transpose();
    for (Eigen::Index v = 0; v < body.vertices.rows(); v += 4)
      f.boxVertices.push_back(body.vertices.row(v).transpose() + shift);
    t.frames.push_back(std::move(f));
  }
  return t;
}

// RMS (px) of the 24 true joints projected with `pose` against the true camera.
double reprojectionRms(const Truth& t, std::size_t j, const Eigen::Isometry3d& pose) {
  double sum = 0;
  int n = 0;
  for (const auto& q : t.frames[j].joints) {
    const auto a = projectWorldPoint(t.camera, t.camPose[j], q);
    const auto b = projectWorldPoint(t.camera, pose, q);
    if (!a || !b) continue;
    sum += (*a - *b).squaredNorm();
    ++n;
  }
  return n ? std::sqrt(sum / n) : 0;
}

double angleDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle() * 180 / std::numbers::pi;
}

TEST(CameraRefinement, CocoMapAndOptions) {
  EXPECT_EQ(smplJointOfCoco(0), -1);   // nose
  EXPECT_EQ(smplJointOfCoco(5), 16);   // left shoulder
  EXPECT_EQ(smplJointOfCoco(10), 21);  // right wrist
  EXPECT_EQ(smplJointOfCoco(11), 1);   // left hip
  EXPECT_EQ(smplJointOfCoco(16), 8);   // right ankle
  EXPECT_EQ(smplJointOfCoco(17), -1);
  CameraRefinementOptions o;
  EXPECT_NO_THROW(o.check());
  o.pixelScale = std::nan("");
  EXPECT_THROW(o.check(), InvalidArgument);
}

// One generated sequence for the tests of this file.
const Truth& generatedTruth() {
  static const test::TempDir dir("camrefine");
  static const Truth t = [] {
    test::generateCaptureCached(synth::lightSynthOptions(6), dir.path() / "seq");
    return loadTruth(dir.path() / "seq");
  }();
  return t;
}

TEST(CameraRefinement, PerturbedExtrinsicComesBackOnAGeneratedSequence) {
  NullJobContext job;
  const Truth& t = generatedTruth();
  // lidar2cam' = P * lidar2cam, so every frame's world -> camera becomes P * cam_pose.
  Eigen::Isometry3d perturb = Eigen::Isometry3d::Identity();
  perturb.linear() =
      Eigen::AngleAxisd(std::numbers::pi / 180, Eigen::Vector3d(0.3, 1, 0.2).normalized())
          .toRotationMatrix();
  perturb.translation() = Eigen::Vector3d(0.02, -0.015, 0.015);  // 2.9 cm
  std::vector<CameraFrameObservation> obs = t.frames;
  for (auto& f : obs) f.worldToCamera = perturb * f.worldToCamera;
  // Missing detections: every 5th visible frame has none, every 7th only its box.
  int visible = 0;
  for (auto& f : obs) {
    if (!f.box) continue;
    if (++visible % 5 == 0)
      f.box.reset(), f.keypoints.reset();
    else if (visible % 7 == 0)
      f.keypoints.reset();
  }
  ASSERT_GT(visible, 20);
  const auto r = refineCameraPerFrame(t.camera, obs, {}, job);
  ASSERT_EQ(r.size(), obs.size());
  double before = 0, after = 0, rotBefore = 0, rotAfter = 0, boxOnlyBefore = 0, boxOnlyAfter = 0;
  int refined = 0, boxOnly = 0;
  for (std::size_t j = 0; j < obs.size(); ++j) {
    if (!obs[j].box && !obs[j].keypoints) {
      EXPECT_FALSE(r[j].refined);
      EXPECT_TRUE(r[j].worldToCamera.isApprox(obs[j].worldToCamera));
      continue;
    }
    // True detections from a calibration 1 degree off: the gate passes every keypoint frame.
    if (obs[j].keypoints) ASSERT_TRUE(r[j].refined) << j;
    const double b = reprojectionRms(t, j, obs[j].worldToCamera);
    const double a = reprojectionRms(t, j, r[j].worldToCamera);
    if (!obs[j].keypoints) {
      boxOnlyBefore += b, boxOnlyAfter += a, ++boxOnly;
      continue;
    }
    EXPECT_LT(r[j].keypointRmsAfter, r[j].keypointRmsBefore) << j;
    before += b, after += a, ++refined;
    rotBefore += angleDeg(obs[j].worldToCamera, t.camPose[j]);
    rotAfter += angleDeg(r[j].worldToCamera, t.camPose[j]);
  }
  ASSERT_GT(refined, 10);
  ASSERT_GT(boxOnly, 0);
  before /= refined, after /= refined, rotBefore /= refined, rotAfter /= refined;
  std::cout << refined << " frames with keypoints: joint reprojection RMS " << before << " -> "
            << after << " px, rotation error " << rotBefore << " -> " << rotAfter << " deg; "
            << boxOnly << " box-only frames: " << boxOnlyBefore / boxOnly << " -> "
            << boxOnlyAfter / boxOnly << " px\n";
  EXPECT_LT(after, 0.25 * before);
  EXPECT_LT(boxOnlyAfter, boxOnlyBefore);
}

// Keypoints and boxes with detector-like noise (0.5 px at this 180-row video, as the
// generator's 3 px at 1080 rows; boxes 2 % of their size), as a fixed-seed draw.
std::vector<CameraFrameObservation> noisyDetections(const Truth& t) {
  std::mt19937 rng(7);
  std::normal_distribution<double> px(0.0, 0.5), frac(0.0, 0.02);
  std::vector<CameraFrameObservation> obs = t.frames;
  for (auto& f : obs) {
    if (f.keypoints)
      for (auto& k : *f.keypoints) k.x += px(rng), k.y += px(rng);
    if (f.box) {
      const double w = f.box->x2 - f.box->x1, h = f.box->y2 - f.box->y1;
      f.box->x1 += w * frac(rng), f.box->x2 += w * frac(rng);
      f.box->y1 += h * frac(rng), f.box->y2 += h * frac(rng);
    }
  }
  return obs;
}

struct Drift {
  double px = 0, deg = 0;  // mean over detected frames: true-joint reprojection, rotation
  int refined = 0, frames = 0;
};

Drift driftFromTruth(const Truth& t, const std::vector<CameraFrameObservation>& obs,
                     const std::vector<CameraFrameRefinement>& r) {
  Drift d;
  for (std::size_t j = 0; j < obs.size(); ++j) {
    if (!obs[j].box && !obs[j].keypoints) continue;
    d.px += reprojectionRms(t, j, r[j].worldToCamera);
    d.deg += angleDeg(r[j].worldToCamera, t.camPose[j]);
    d.refined += r[j].refined;
    ++d.frames;
  }
  d.px /= std::max(1, d.frames), d.deg /= std::max(1, d.frames);
  return d;
}

TEST(CameraRefinement, ARightCalibrationStaysRightAgainstNoisyDetections) {
  NullJobContext job;
  const Truth& t = generatedTruth();
  const auto obs = noisyDetections(t);  // worldToCamera = the true pose
  CameraRefinementOptions ungated;
  ungated.gate = false;
  const Drift without = driftFromTruth(t, obs, refineCameraPerFrame(t.camera, obs, ungated, job));
  const auto r = refineCameraPerFrame(t.camera, obs, {}, job);
  const Drift with = driftFromTruth(t, obs, r);
  std::cout << with.frames << " detected frames; without the gate " << without.px << " px, "
            << without.deg << " deg off the truth; with it " << with.px << " px, " << with.deg
            << " deg (" << with.refined << " frames refined)\n";
  ASSERT_GT(with.frames, 20);
  EXPECT_GT(without.px, 0.05);  // fitting the noise moves a right calibration
  EXPECT_LT(with.px, 0.05);
  EXPECT_LT(with.deg, 0.05);
  for (std::size_t j = 0; j < r.size(); ++j)
    if (!r[j].refined) EXPECT_TRUE(r[j].worldToCamera.isApprox(obs[j].worldToCamera)) << j;
}

TEST(CameraRefinement, AWrongCalibrationImprovesAgainstNoisyDetections) {
  NullJobContext job;
  const Truth& t = generatedTruth();
  auto obs = noisyDetections(t);
  Eigen::Isometry3d perturb = Eigen::Isometry3d::Identity();
  perturb.linear() =
      Eigen::AngleAxisd(std::numbers::pi / 180, Eigen::Vector3d(0.3, 1, 0.2).normalized())
          .toRotationMatrix();
  perturb.translation() = Eigen::Vector3d(0.02, -0.015, 0.015);
  std::vector<CameraFrameRefinement> start(obs.size());
  for (std::size_t j = 0; j < obs.size(); ++j)
    start[j].worldToCamera = obs[j].worldToCamera = perturb * obs[j].worldToCamera;
  const Drift before = driftFromTruth(t, obs, start);
  const Drift after = driftFromTruth(t, obs, refineCameraPerFrame(t.camera, obs, {}, job));
  std::cout << "1 deg off: " << before.px << " -> " << after.px << " px, " << before.deg << " -> "
            << after.deg << " deg (" << after.refined << " of " << after.frames
            << " frames refined)\n";
  EXPECT_LT(after.px, 0.5 * before.px);
  EXPECT_LT(after.deg, 0.6 * before.deg);
}

TEST(CameraRefinement, ImplausibleCorrectionsAreRefused) {
  NullJobContext job;
  const Truth& t = generatedTruth();
  auto obs = noisyDetections(t);
  Eigen::Isometry3d perturb = Eigen::Isometry3d::Identity();
  perturb.linear() =
      Eigen::AngleAxisd(std::numbers::pi / 180, Eigen::Vector3d(0, 1, 0)).toRotationMatrix();
  for (auto& f : obs) f.worldToCamera = perturb * f.worldToCamera;
  CameraRefinementOptions tight;
  tight.maxRotation = 0.001;  // 0.06 deg: the needed 1 deg is "implausible"
  const auto r = refineCameraPerFrame(t.camera, obs, tight, job);
  int gated = 0;
  for (std::size_t j = 0; j < r.size(); ++j) {
    EXPECT_FALSE(r[j].refined) << j;
    EXPECT_TRUE(r[j].worldToCamera.isApprox(obs[j].worldToCamera)) << j;
    gated += r[j].gated;
  }
  EXPECT_GT(gated, 20);
}

}  // namespace
}  // namespace s4d::fit
