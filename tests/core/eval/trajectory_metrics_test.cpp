// APE / RPE / Umeyama / association / statistics on hand-computable cases.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/base/error.h"
#include "core/eval/ape.h"
#include "core/eval/rpe.h"
#include "core/eval/statistics.h"
#include "core/eval/trajectory_association.h"
#include "core/eval/umeyama.h"

namespace s4d::eval {
namespace {

// A wiggly 3D path (not collinear) with turning orientation, 1 pose per 0.1 s.
using Pair = std::pair<std::size_t, std::size_t>;

Trajectory curvePath(std::size_t n) {
  Trajectory t(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = static_cast<double>(i);
    t[i].time = 100.0 + 0.1 * s;
    t[i].translation = Eigen::Vector3d(std::cos(0.3 * s) * 2.0, 0.5 * s, std::sin(0.2 * s));
    t[i].rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * s, Eigen::Vector3d::UnitZ()) *
                                       Eigen::AngleAxisd(0.02 * s, Eigen::Vector3d::UnitX()));
  }
  return t;
}

Similarity3 knownSimilarity(double scale) {
  Similarity3 s;
  s.rotation = (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  s.translation = Eigen::Vector3d(4, -2, 1.5);
  s.scale = scale;
  return s;
}

TEST(ErrorStatistics, KnownVector) {
  const std::vector<double> e{1, 2, 3, 4};
  const ErrorStatistics s = computeStatistics(e);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.sse, 30.0);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // population, not sample (1.29)
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 4);
  const std::vector<double> odd{5, 1, 3};
  EXPECT_DOUBLE_EQ(computeStatistics(odd).median, 3);
  EXPECT_THROW(computeStatistics(std::vector<double>{}), InvalidArgument);
  EXPECT_THROW(computeStatistics(std::vector<double>{1, NAN}), InvalidArgument);
}

TEST(Umeyama, RecoversAKnownSimilarity) {
  const Trajectory t = curvePath(30);
  PointRows src(30, 3), dst(30, 3);
  const Similarity3 truth = knownSimilarity(2.5);
  for (int i = 0; i < 30; ++i) {
    src.row(i) = t[i].translation.transpose();
    dst.row(i) = truth.apply(t[i].translation).transpose();
  }
  const Similarity3 s = umeyamaAlignment(src, dst, true);
  EXPECT_NEAR(s.scale, 2.5, 1e-12);
  EXPECT_LT((s.rotation - truth.rotation).norm(), 1e-12);
  EXPECT_LT((s.translation - truth.translation).norm(), 1e-11);
  const Similarity3 rigid = umeyamaAlignment(src, dst, false);
  EXPECT_DOUBLE_EQ(rigid.scale, 1.0);
  EXPECT_LT((rigid.rotation - truth.rotation).norm(), 1e-12);  // rotation independent of c
}

TEST(Umeyama, MirroredPointsGiveAProperRotation) {
  // Target = source mirrored in z: the best proper rotation is not the mirror; with
  // points spread in x/y and flat in z, it is the identity and det(R) = +1.
  PointRows src(4, 3), dst(4, 3);
  src << 1, 0, 0.1, -1, 0, 0.1, 0, 2, -0.1, 0, -2, -0.1;  // z uncorrelated with x, y
  dst = src;
  dst.col(2) *= -1;
  const Similarity3 s = umeyamaAlignment(src, dst, false);
  EXPECT_NEAR(s.rotation.determinant(), 1.0, 1e-12);
  EXPECT_LT((s.rotation - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(Umeyama, DegenerateAndMismatchedInputsAreRefused) {
  PointRows line(5, 3);
  for (int i = 0; i < 5; ++i) line.row(i) << i, 2 * i, 0;
  EXPECT_THROW(umeyamaAlignment(line, line, true), InvalidArgument);
  EXPECT_THROW(umeyamaAlignment(line, line.topRows(3), true), InvalidArgument);
}

TEST(Ape, ZeroAfterTheRightAlignment) {
  const Trajectory ref = curvePath(50);
  Trajectory rigid = ref, scaled = ref;
  applySimilarity(rigid, knownSimilarity(1.0));
  applySimilarity(scaled, knownSimilarity(0.4));
  ApeOptions o;
  o.alignment.mode = TrajectoryAlignment::Se3;
  EXPECT_LT(computeApe(ref, rigid, o).statistics.max, 1e-10);
  o.alignment.mode = TrajectoryAlignment::Sim3;
  const ApeResult sim = computeApe(ref, scaled, o);
  EXPECT_LT(sim.statistics.max, 1e-10);
  EXPECT_NEAR(sim.alignment.scale, 1 / 0.4, 1e-10);
  // Rotation errors vanish too: the alignment turns the orientations.
  o.relation = PoseRelation::RotationAngleDeg;
  EXPECT_LT(computeApe(ref, scaled, o).statistics.max, 1e-6);
  o.relation = PoseRelation::Full;
  EXPECT_LT(computeApe(ref, scaled, o).statistics.max, 1e-9);
  // Origin alignment undoes a rigid motion exactly (first poses coincide).
  o.relation = PoseRelation::TranslationPart;
  o.alignment.mode = TrajectoryAlignment::Origin;
  EXPECT_LT(computeApe(ref, rigid, o).statistics.max, 1e-10);
}

TEST(Ape, KnownValuesWithoutAlignment) {
  const Trajectory ref = curvePath(20);
  Trajectory est = ref;
  for (auto& p : est) p.translation += Eigen::Vector3d(3, 4, 0);  // 5 m everywhere
  const ApeResult r = computeApe(ref, est);
  EXPECT_NEAR(r.statistics.rmse, 5.0, 1e-12);
  EXPECT_NEAR(r.statistics.std, 0.0, 1e-12);
  EXPECT_NEAR(r.statistics.sse, 20 * 25.0, 1e-9);
  // A constant 10 degree yaw offset about each body's own axis: angle error 10 deg.
  for (auto& p : est)
    p.rotation = p.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(10 * std::numbers::pi / 180,
                                                                   Eigen::Vector3d::UnitY()));
  ApeOptions o;
  o.relation = PoseRelation::RotationAngleDeg;
  EXPECT_NEAR(computeApe(ref, est, o).statistics.mean, 10.0, 1e-9);
  o.relation = PoseRelation::RotationAngleRad;
  EXPECT_NEAR(computeApe(ref, est, o).statistics.max, 10 * std::numbers::pi / 180, 1e-12);
  // ||R - I||_F = 2 sqrt(2) sin(theta / 2).
  o.relation = PoseRelation::RotationPart;
  EXPECT_NEAR(computeApe(ref, est, o).statistics.min,
              2 * std::sqrt(2.0) * std::sin(5 * std::numbers::pi / 180), 1e-12);
  EXPECT_THROW(computeApe(ref, Trajectory(ref.begin(), ref.begin() + 5)), InvalidArgument);
}

// Constant velocity 1 m per frame along x; the estimate moves 1.1 m per frame.
TEST(Rpe, ConstantVelocityPathHasAKnownError) {
  Trajectory ref(11), est(11);
  for (int i = 0; i < 11; ++i) {
    ref[i].time = est[i].time = i;
    ref[i].translation = Eigen::Vector3d(i, 0, 0);
    est[i].translation = Eigen::Vector3d(1.1 * i, 0, 0);
  }
  RpeResult r = computeRpe(ref, est);
  ASSERT_EQ(r.pairs.size(), 10u);
  EXPECT_NEAR(r.statistics.mean, 0.1, 1e-12);
  EXPECT_NEAR(r.statistics.std, 0.0, 1e-12);
  RpeOptions o;
  o.delta = 3;
  r = computeRpe(ref, est, o);
  ASSERT_EQ(r.pairs.size(), 3u);  // (0,3) (3,6) (6,9)
  EXPECT_EQ(r.pairs[2], Pair(6, 9));
  EXPECT_NEAR(r.statistics.max, 0.3, 1e-12);
  o.allPairs = true;
  EXPECT_EQ(computeRpe(ref, est, o).pairs.size(), 8u);  // i = 0..7
  // Metres (consecutive): the ESTIMATE's path crosses 2 m at ids 2, 4, 6, 8, 10.
  o = {};
  o.unit = DeltaUnit::Meters;
  o.delta = 2.0;
  r = computeRpe(ref, est, o);
  ASSERT_EQ(r.pairs.size(), 4u);
  EXPECT_EQ(r.pairs[0], Pair(2, 4));
  EXPECT_NEAR(r.statistics.mean, 0.2, 1e-12);
  o.pairsFromReference = true;  // 1 m steps: ids 2, 4, ... as well, same result
  EXPECT_EQ(computeRpe(ref, est, o).pairs.size(), 4u);
  // Metres, all pairs: j whose path from i is nearest 2.2 m on the estimate = i + 2.
  o = {};
  o.unit = DeltaUnit::Meters;
  o.delta = 2.2;
  o.allPairs = true;
  r = computeRpe(ref, est, o);
  ASSERT_EQ(r.pairs.size(), 9u);
  EXPECT_EQ(r.pairs[0], Pair(0, 2));
  o.delta = 100;
  EXPECT_THROW(computeRpe(ref, est, o), InvalidArgument);  // empty index list
  o = {};
  o.delta = 1.5;
  EXPECT_THROW(computeRpe(ref, est, o), InvalidArgument);  // frames must be integral
}

TEST(Rpe, RotationDriftPerFrame) {
  Trajectory ref(6), est(6);
  for (int i = 0; i < 6; ++i) {
    ref[i].translation = est[i].translation = Eigen::Vector3d(i, 0.1 * i * i, 0);
    est[i].rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.01 * i, Eigen::Vector3d::UnitZ()));
  }
  RpeOptions o;
  o.relation = PoseRelation::RotationAngleRad;
  EXPECT_NEAR(computeRpe(ref, est, o).statistics.mean, 0.01, 1e-12);
}

TEST(Association, NearestWithinMaxDiffAndOffset) {
  Trajectory ref(5), est(3);
  for (int i = 0; i < 5; ++i) ref[i].time = i;  // 0 1 2 3 4
  est[0].time = 0.995;                          // -> ref 1 (0.005)
  est[1].time = 2.5;                            // tie 2 / 3: argmin picks 2 -> but 0.5 > max
  est[2].time = 3.02;                           // 0.02 > 0.01: dropped
  AssociatedTrajectories a = associateByTime(ref, est);
  ASSERT_EQ(a.referenceIndices.size(), 1u);
  EXPECT_EQ(a.referenceIndices[0], 1u);
  EXPECT_EQ(a.estimateIndices[0], 0u);
  AssociationOptions o;
  o.maxTimeDifference = 0.5;
  a = associateByTime(ref, est, o);
  ASSERT_EQ(a.referenceIndices.size(), 3u);
  EXPECT_EQ(a.referenceIndices[1], 2u);  // the tie goes to the earlier pose
  EXPECT_EQ(a.referenceIndices[2], 3u);
  // Offset: est + 1.0 s lands on ref 2, 3.5 (tie -> 3), 4.02 -> 4.
  o.maxTimeDifference = 0.03;
  o.estimateTimeOffset = 1.0;
  a = associateByTime(ref, est, o);
  ASSERT_EQ(a.referenceIndices.size(), 2u);
  EXPECT_EQ(a.referenceIndices[0], 2u);
  EXPECT_EQ(a.referenceIndices[1], 4u);
  o.estimateTimeOffset = 50;
  EXPECT_THROW(associateByTime(ref, est, o), InvalidArgument);
}

TEST(Association, LongerEstimateIsSearchedFromTheReference) {
  Trajectory ref(2), est(6);
  ref[0].time = 1.0;
  ref[1].time = 2.0;
  for (int i = 0; i < 6; ++i) est[i].time = 0.4 * i;  // 0 .4 .8 1.2 1.6 2.0
  AssociationOptions o;
  o.maxTimeDifference = 0.25;
  const AssociatedTrajectories a = associateByTime(ref, est, o);
  ASSERT_EQ(a.estimateIndices.size(), 2u);
  EXPECT_EQ(a.estimateIndices[0], 2u);  // |0.8 - 1| = 0.2 < |1.2 - 1| (rounding aside)
  EXPECT_EQ(a.estimateIndices[1], 5u);
}

}  // namespace
}  // namespace s4d::eval
