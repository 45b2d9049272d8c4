// LBS: closed-form cases on the procedural model.
#include <gtest/gtest.h>

#include <random>

#include "body_test_util.h"
#include "core/base/error.h"
#include "core/body/body_parts.h"
#include "core/body/lbs.h"

using namespace s4d;

namespace {

SmplPose randomPose(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  SmplPose p;
  for (double& v : p) v = n(rng);
  return p;
}

std::vector<bool> subtreeOf(int root) {
  std::vector<bool> in(24, false);
  in[root] = true;
  for (int j = root + 1; j < 24; ++j) in[j] = kSmplParents[j] >= 0 && in[kSmplParents[j]];
  return in;
}

}  // namespace

TEST(Lbs, ZeroPoseAndBetasReturnTheTemplateAndRegressedJoints) {
  const BodyModel& m = test::proceduralModel();
  const ShapedBody s = shapeBody(m, {});
  const BodyFrame f = evaluateFrame(m, s, SmplPose{}, Eigen::Vector3d::Zero());
  EXPECT_LT((f.vertices - m.vTemplate()).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::MatrixXd j = m.jointRegressor() * m.vTemplate();
  EXPECT_LT((f.joints - j).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Lbs, RodriguesMatchesEigenAndIsExactNearZero) {
  const Eigen::Vector3d r(0.3, -1.2, 2.0);
  const Eigen::Matrix3d e = Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix();
  EXPECT_LT((rodrigues(r) - e).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(rodrigues(Eigen::Vector3d::Zero()), Eigen::Matrix3d::Identity());
  const Eigen::Matrix3d tiny = rodrigues(Eigen::Vector3d(1e-13, 0, 0));
  EXPECT_NEAR(tiny(2, 1), 1e-13, 1e-28);
}

TEST(Lbs, SingleJointRotationMovesOnlyItsSubtreeAndKeepsTheJointFixed) {
  const BodyModel& m = test::proceduralModel();
  const ShapedBody s = shapeBody(m, {});
  const BodyFrame rest = evaluateFrame(m, s, SmplPose{}, Eigen::Vector3d::Zero());
  SmplPose p{};
  const int elbow = smpl_joint::kLeftElbow;
  p[3 * elbow + 1] = 1.2;  // bend about the vertical axis
  const BodyFrame bent = evaluateFrame(m, s, p, Eigen::Vector3d::Zero());
  const auto sub = subtreeOf(elbow);
  for (int j = 0; j < 24; ++j) {
    const double moved = (bent.joints.row(j) - rest.joints.row(j)).norm();
    if (sub[j] && j != elbow) {
      EXPECT_GT(moved, 0.05) << j;
    } else {
      EXPECT_LT(moved, 1e-12) << j;
    }
  }
  EXPECT_NEAR((bent.joints.row(20) - bent.joints.row(elbow)).norm(),
              (rest.joints.row(20) - rest.joints.row(elbow)).norm(), 1e-12);
  // Vertices that neither follow the subtree nor carry the elbow's corrective stay put.
  int still = 0, movedCount = 0;
  for (int v = 0; v < m.vertexCount(); ++v) {
    double onSubtree = 0;
    for (int j = 0; j < 24; ++j) onSubtree += sub[j] ? m.weights()(v, j) : 0.0;
    const double corrective = m.posedirs().block(3 * v, 9 * (elbow - 1), 3, 9).cwiseAbs().sum();
    const double d = (bent.vertices.row(v) - rest.vertices.row(v)).norm();
    if (onSubtree == 0 && corrective == 0) {
      ASSERT_LT(d, 1e-12) << v;
      ++still;
    } else if (d > 1e-6) {
      ++movedCount;
    }
  }
  EXPECT_GT(still, m.vertexCount() / 2);
  EXPECT_GT(movedCount, 100);
}

TEST(Lbs, GlobalRotationTurnsAboutThePelvisAndRigidMotionTransformsTheRestMesh) {
  const BodyModel& m = test::proceduralModel();
  std::array<double, 10> betas{0.5, -1.0, 0.3, 0, 0, 0, 0, 0, 0.2, 0};
  const ShapedBody s = shapeBody(m, betas);
  SmplPose p{};
  const Eigen::Vector3d orient(0.4, -2.1, 0.7), trans(1.5, -0.3, 4.0);
  p[0] = orient.x(), p[1] = orient.y(), p[2] = orient.z();
  const BodyFrame f = evaluateFrame(m, s, p, trans);
  const Eigen::Vector3d j0 = s.joints.row(0).transpose();
  EXPECT_LT((f.joints.row(0).transpose() - (j0 + trans)).norm(), 1e-12);
  const Eigen::Matrix3d r = rodrigues(orient);
  for (int v = 0; v < m.vertexCount(); v += 7) {
    const Eigen::Vector3d expected = r * (s.vertices.row(v).transpose() - j0) + j0 + trans;
    ASSERT_LT((f.vertices.row(v).transpose() - expected).norm(), 1e-12) << v;
  }
  // Per-joint transforms agree with the joints and the skinning.
  for (int j = 0; j < 24; ++j) {
    const Eigen::Isometry3d t = f.transforms.skinningTransform(j);
    EXPECT_LT((t * s.joints.row(j).transpose() - f.joints.row(j).transpose()).norm(), 1e-12);
    EXPECT_LT((f.transforms.rotation[j] - r).norm(), 1e-12);
  }
}

TEST(Lbs, ReframingRootUnderARigidTransformMovesTheWholeBodyRigidly) {
  const BodyModel& m = test::proceduralModel();
  std::mt19937 rng(7);
  std::array<double, 10> betas{1.0, 0.5, -0.5, 0.2, 0, 0, 0.3, 0, 0, -0.4};
  const ShapedBody s = shapeBody(m, betas);
  SmplPose p = randomPose(rng, 0.3);
  Eigen::Vector3d trans(0.2, 1.0, -3.0);
  const BodyFrame before = evaluateFrame(m, s, p, trans);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rodrigues(Eigen::Vector3d(1.5708, 0.2, -0.4));  // e.g. Y-up -> Z-up
  T.translation() = Eigen::Vector3d(10, -2, 0.5);
  Eigen::Vector3d orient(p[0], p[1], p[2]);
  reframeRoot(T, s.joints.row(0).transpose(), orient, trans);
  p[0] = orient.x(), p[1] = orient.y(), p[2] = orient.z();
  const BodyFrame after = evaluateFrame(m, s, p, trans);
  double worst = 0;
  for (int v = 0; v < m.vertexCount(); ++v)
    worst = std::max(
        worst, (after.vertices.row(v).transpose() - T * before.vertices.row(v).transpose()).norm());
  EXPECT_LT(worst, 1e-9);
  // The naive re-framing (R * trans + t) shifts the body by (R - I) J0: that is the trap.
  const Eigen::Vector3d shift =
      (T.linear() - Eigen::Matrix3d::Identity()) * s.joints.row(0).transpose();
  EXPECT_GT(shift.norm(), 0.1);
}

TEST(Lbs, MotionBatchesAndThreadsAgreeWithSingleFrames) {
  const BodyModel& m = test::proceduralModel();
  std::mt19937 rng(3);
  SmplMotion motion;
  motion.betas = {0.3, -0.2, 0.1, 0, 0.5, 0, 0, 0, 0, 0.1};
  for (int i = 0; i < 37; ++i) {
    motion.poses.push_back(randomPose(rng, 0.4));
    motion.trans.emplace_back(0.1 * i, 0.0, -0.05 * i);
  }
  const ShapedBody s = shapeBody(m, motion.betas);
  const MotionMeshes one = evaluateMotion(m, motion, {.threads = 1, .batchFrames = 5});
  const MotionMeshes two = evaluateMotion(m, motion, {.threads = 2, .batchFrames = 8});
  const MotionMeshes generic = evaluateMotion(m, motion, {.threads = 1, .simd = false});
  const MotionMeshes jointsOnly = evaluateMotion(m, motion, {.withVertices = false, .threads = 2});
  ASSERT_EQ(one.vertices.size(), 37u);
  EXPECT_TRUE(jointsOnly.vertices.empty());
  for (int i = 0; i < 37; ++i) {
    const BodyFrame f = evaluateFrame(m, s, motion.poses[i], motion.trans[i]);
    EXPECT_LT((one.vertices[i] - f.vertices).cwiseAbs().maxCoeff(), 1e-12) << i;
    EXPECT_LT((two.vertices[i] - f.vertices).cwiseAbs().maxCoeff(), 1e-12) << i;
    EXPECT_LT((generic.vertices[i] - f.vertices).cwiseAbs().maxCoeff(), 1e-12) << i;
    EXPECT_EQ(jointsOnly.joints[i], f.joints);
    EXPECT_EQ(one.joints[i], f.joints);
  }
  // Streaming gives the same frames, each exactly once.
  std::vector<int> seen(37, 0);
  forEachBodyFrame(m, motion, {.threads = 2, .batchFrames = 4},
                   [&](std::size_t f, const JointMatrix& j, const VertexMatrix& v) {
                     ++seen[f];
                     EXPECT_EQ(j, one.joints[f]);
                     EXPECT_LT((v - one.vertices[f]).cwiseAbs().maxCoeff(), 1e-12);
                   });
  EXPECT_EQ(seen, std::vector<int>(37, 1));
  CancellableJobContext job;
  job.cancel();
  EXPECT_THROW(evaluateMotion(m, motion, {.threads = 2}, &job), Cancelled);
  EXPECT_THROW(evaluateMotion(m, motion, {.threads = 1}, &job), Cancelled);
  motion.trans.pop_back();
  EXPECT_THROW(evaluateMotion(m, motion), InvalidArgument);
}
