// Unit tests of the generator's parts against closed-form answers.

#include <gtest/gtest.h>

#include <cmath>

#include "core/base/error.h"
#include "core/synth/performer_script.h"
#include "core/synth/random.h"
#include "core/synth/renderer.h"
#include "core/synth/scanner_rig.h"
#include "core/synth/scene.h"
#include "core/synth/synth_options.h"
#include "core/synth/triangle_bvh.h"

namespace s4d::synth {
namespace {

TEST(SynthRng, SameSeedSameStreamAndNormalMoments) {
  Rng a(7, kRngLidar, 3), b(7, kRngLidar, 3), c(7, kRngLidar, 4);
  double sum = 0, sum2 = 0;
  bool differs = false;
  for (int i = 0; i < 200000; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    differs |= x != c.normal();
    sum += x;
    sum2 += x * x;
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(sum / 200000, 0.0, 0.01);
  EXPECT_NEAR(sum2 / 200000, 1.0, 0.01);
}

TEST(SynthScene, RayCastsAndHeightsMatchTheLayout) {
  const SceneLayout L;
  const Scene s = buildDefaultScene(L);
  const auto hit = s.intersect({0, 0, 2}, {0, 0, -1}, 0, 100);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 2.0, 1e-9);
  EXPECT_NEAR(hit->normal.z(), 1.0, 1e-12);
  // Step 3 (0-based) of the stairs is 4 risers high; the ramp's middle is half the platform.
  const double tread = (L.stairsX1 - L.stairsX0) / L.stairSteps;
  EXPECT_NEAR(s.heightAt(L.stairsX0 + 3.5 * tread, 7.0), 4 * L.platformHeight / L.stairSteps, 1e-9);
  EXPECT_NEAR(s.heightAt(11.5, 7.0), L.platformHeight, 1e-9);
  EXPECT_NEAR(s.heightAt((L.platformX1 + L.rampX1) / 2, 7.0), L.platformHeight / 2, 1e-9);
  // Horizontal ray into the back wall (y = 13).
  const auto wall = s.intersect({0, 10, 1}, {0, 1, 0}, 0, 100);
  ASSERT_TRUE(wall);
  EXPECT_NEAR(wall->distance, 3.0, 1e-9);
  EXPECT_NEAR(wall->normal.y(), -1.0, 1e-12);
  // Tree trunk at (-2, 9), radius 0.18.
  const auto trunk = s.intersect({-4, 9, 1}, {1, 0, 0}, 0, 100);
  ASSERT_TRUE(trunk);
  EXPECT_NEAR(trunk->distance, 2.0 - 0.18, 1e-9);
}

TEST(SynthBvh, AgreesWithBruteForceOnTheSceneMesh) {
  const FaceColoredMesh m = buildDefaultScene().triangulate(2.0);
  const TriangleBvh bvh(m.vertices, m.faces);
  Rng rng(3);
  int hits = 0;
  for (int r = 0; r < 300; ++r) {
    const Eigen::Vector3d o(rng.uniform(-3, 20), rng.uniform(-5, 12), rng.uniform(0.3, 3));
    const Eigen::Vector3d d =
        Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
    double best = 1e9;
    for (const auto& f : m.faces) {  // brute force Moller-Trumbore in double
      const Eigen::Vector3d a = m.vertices[f[0]].cast<double>();
      const Eigen::Vector3d e1 = m.vertices[f[1]].cast<double>() - a,
                            e2 = m.vertices[f[2]].cast<double>() - a;
      const Eigen::Vector3d p = d.cross(e2);
      const double det = e1.dot(p);
      if (std::abs(det) < 1e-12) continue;
      const Eigen::Vector3d s = o - a;
      const double u = s.dot(p) / det, v = d.dot(s.cross(e1)) / det;
      const double t = e2.dot(s.cross(e1)) / det;
      if (u >= 0 && v >= 0 && u + v <= 1 && t > 1e-6) best = std::min(best, t);
    }
    const auto h = bvh.intersect(o, d, 1e-6, 1e9);
    if (best < 1e9) {
      ASSERT_TRUE(h) << "ray " << r;
      EXPECT_NEAR(h->distance, best, 1e-4);
      ++hits;
    } else {
      EXPECT_FALSE(h);
    }
  }
  EXPECT_GT(hits, 100);
}

TEST(SynthRenderer, UndistortionInvertsOpenCvDistortion) {
  const RigCalibration rig = makeRig(1920, 1080, 30, 45);
  const CameraIntrinsics& k = rig.intrinsics;
  for (const Eigen::Vector3d p : {Eigen::Vector3d(0.3, -0.2, 1.0), Eigen::Vector3d(-1.2, 0.5, 1.0),
                                  Eigen::Vector3d(1.4, 0.8, 1.0)}) {
    const auto px = projectCameraPoint(k, p);
    ASSERT_TRUE(px);
    const Eigen::Vector2d n(((*px).x() - k.cx) / k.fx, ((*px).y() - k.cy) / k.fy);
    const Eigen::Vector2d u = undistortNormalized(k, n);
    EXPECT_NEAR(u.x(), p.x(), 1e-9);
    EXPECT_NEAR(u.y(), p.y(), 1e-9);
  }
  // The map sends the principal point to the canvas' principal point.
  const DistortionMap map(k);
  const int u = static_cast<int>(k.cx), v = static_cast<int>(k.cy);
  const std::size_t i = static_cast<std::size_t>(v) * k.width + u;
  EXPECT_NEAR(map.mapX()[i] - map.canvasCx(), u - k.cx, 0.01);
  EXPECT_NEAR(map.mapY()[i] - map.canvasCy(), v - k.cy, 0.01);
}

TEST(SynthScript, JumpsBracketTheMotionAndRootFacesTheHeading) {
  const PerformerScript s = PerformerScript::build(20.0);
  const auto apex = s.jumpApexTimes();
  ASSERT_EQ(apex.size(), 4u);
  EXPECT_LT(apex[1], 3.0);
  EXPECT_GT(apex[2], 17.0);
  // Walk, run, turn and stairs all happen in a 20 s capture.
  bool seen[6] = {};
  for (const auto& seg : s.segments()) seen[static_cast<int>(seg.activity)] = true;
  for (bool b : seen) EXPECT_TRUE(b);
  // Lift at an apex is g T^2 / 8 for the flight time T.
  EXPECT_NEAR(s.at(apex[0]).lift, kGravity * kJumpFlight * kJumpFlight / 8, 1e-9);
  // SMPL's facing (+z) maps to the heading, its up (+y) to world +z.
  const Eigen::Vector3d aa = rootAxisAngle(0.7, 0.0);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(aa.norm(), aa.normalized()).toRotationMatrix();
  EXPECT_NEAR(
      (R * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(std::cos(0.7), std::sin(0.7), 0)).norm(), 0,
      1e-12);
  EXPECT_NEAR((R * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-12);
}

TEST(SynthOptions, CheckRejectsBadValues) {
  SynthOptions o;
  EXPECT_NO_THROW(o.check());
  EXPECT_NO_THROW(lightSynthOptions().check());
  o.seconds = 1;
  EXPECT_THROW(o.check(), InvalidArgument);
  o = SynthOptions();
  o.videoWidth = 321;
  EXPECT_THROW(o.check(), InvalidArgument);
  o = SynthOptions();
  o.rangeNoise = std::nan("");
  EXPECT_THROW(o.check(), InvalidArgument);
  o = SynthOptions();
  o.lidarBeams = 0;
  EXPECT_THROW(o.check(), InvalidArgument);
}

}  // namespace
}  // namespace s4d::synth
