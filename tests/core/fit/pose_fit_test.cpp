// The body-pose part of the joint fit: the posed kinematic chain against SMPL forward
// kinematics (closed form), and a toy walk whose IMU knee and hip are off while the human
// points are sampled from the true pose.

#include <gtest/gtest.h>

#include "core/body/lbs.h"
#include "core/fit/frame_geometry.h"
#include "core/fit/pose_chain.h"
#include "core/fit/segment_fitter.h"
#include "fit_test_helpers.h"

namespace s4d::fit {
namespace {

using testing::jointsOf;
using testing::walkingInput;

Eigen::Vector3d axisAngle(const SmplPose& p, int j) {
  return Eigen::Vector3d(p[3 * j], p[3 * j + 1], p[3 * j + 2]);
}

// pose with joint j's local rotation R_j exp(d).
void applyLocal(SmplPose& p, int j, const Eigen::Vector3d& d) {
  const Eigen::AngleAxisd aa(rodrigues(axisAngle(p, j)) * rodrigues(d));
  const Eigen::Vector3d v = aa.angle() * aa.axis();
  for (int c = 0; c < 3; ++c) p[3 * j + c] = v[c];
}

TEST(PoseChain, MatchesForwardKinematicsOfTheCorrectedPose) {
  FitInput in = walkingInput(1, 0.0);
  in.frames[0].imuPose[4 * 3] = 0.4;  // a bent left knee
  in.frames[0].imuPose[1 * 3 + 1] = 0.2;
  NullJobContext job;
  const BodyGeometry g = computeBodyGeometry(in, 0, 0, FitOptions{}, job);
  const PoseLayout layout({1, 4, 7, 3});  // left hip, knee, ankle, spine1
  const std::vector<double> q = {0.05, -0.1, 0.02, 0.3, 0.0, -0.05, 0.0, 0.1, 0.1, 0.02, 0, 0.04};
  PosedChain<double> chain;
  computePosedChain(g.frames[0], g.parents, layout, q.data(), chain);
  SmplPose truth = in.frames[0].imuPose;
  for (std::size_t s = 0; s < layout.joints.size(); ++s)
    applyLocal(truth, layout.joints[s], Eigen::Vector3d(q[3 * s], q[3 * s + 1], q[3 * s + 2]));
  const JointMatrix want = jointsOf(in, truth, in.frames[0].imuTrans);
  const Eigen::Vector3d origin = g.restPelvis + in.frames[0].imuTrans;
  for (int j = 0; j < 24; ++j) {
    const Eigen::Vector3d got(chain.p[j][0], chain.p[j][1], chain.p[j][2]);
    EXPECT_LT((got + origin - want.row(j).transpose()).norm(), 1e-9) << "joint " << j;
  }
  // Joints off the corrected chains do not move; the right leg stays exactly put.
  EXPECT_FALSE(chain.moved[2]);
  EXPECT_FALSE(chain.moved[5]);
  EXPECT_TRUE(chain.moved[10]);  // left foot: below the ankle
  EXPECT_TRUE(chain.moved[12]);  // neck: below spine1
  // A point skinned by the knee moves rigidly with it.
  const Eigen::Vector3d a = g.frames[0].jointOffsets[7] + Eigen::Vector3d(0.01, 0.02, -0.03);
  double out[3];
  posePoint(chain, g.frames[0], 4, a, out);
  const Eigen::Vector3d moved(out[0], out[1], out[2]);
  const Eigen::Vector3d knee(chain.p[4][0], chain.p[4][1], chain.p[4][2]);
  EXPECT_NEAR((moved - knee).norm(), (a - g.frames[0].jointOffsets[4]).norm(), 1e-12);
}

TEST(PoseChain, NullPoseBlockIsTheImuPose) {
  const FitInput in = walkingInput(1, 0.0);
  NullJobContext job;
  const BodyGeometry g = computeBodyGeometry(in, 0, 0, FitOptions{}, job);
  const PoseLayout layout({1, 2});
  PosedChain<double> chain;
  computePosedChain<double>(g.frames[0], g.parents, layout, nullptr, chain);
  for (int j = 0; j < 24; ++j) EXPECT_FALSE(chain.moved[j]);
  double out[3];
  posePoint(chain, g.frames[0], 1, Eigen::Vector3d(1, 2, 3), out);
  EXPECT_EQ(out[0], 1);
  EXPECT_EQ(out[2], 3);
}

// Truth: a walk with bent knees; the IMU's left hip and knee are 0.15 rad off (its
// translation is right). Root-only cannot fix the leg; the posed fit must.
TEST(PoseFitToy, RecoversLegJointErrors) {
  FitInput in = walkingInput(20, 1.0, 0.008);
  std::vector<SmplPose> truth;
  std::vector<Eigen::Vector3d> trans;
  for (auto& f : in.frames) {
    truth.push_back(f.imuPose);
    trans.push_back(f.imuTrans);
    applyLocal(f.imuPose, 4, Eigen::Vector3d(0.15, 0, 0));
    applyLocal(f.imuPose, 1, Eigen::Vector3d(-0.15, 0, 0));
  }
  const auto legError = [&](const FitResult& r) {
    double sum = 0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const JointMatrix a = jointsOf(in, r.poses[i], r.trans[i]);
      const JointMatrix b = jointsOf(in, truth[i], trans[i]);
      for (const int j : {4, 7, 10}) sum += (a.row(j) - b.row(j)).norm();
    }
    return sum / (3.0 * r.size());
  };
  NullJobContext job;
  FitOptions o;
  o.threads = 1;
  o.poseMode = 0;
  const FitResult root = fitSegment(in, 0, 19, o, job);
  o.poseMode = 1;
  const FitResult posed = fitSegment(in, 0, 19, o, job);
  std::printf("left leg joint error (mm): IMU-root fit %.1f, posed fit %.1f\n",
              1000 * legError(root), 1000 * legError(posed));
  EXPECT_GT(legError(root), 0.02);
  EXPECT_LT(legError(posed), 0.5 * legError(root));
  EXPECT_GT(posed.final.posePrior, 0.0);
  EXPECT_EQ(root.final.posePrior, 0.0);
  // The data fit improves where the pose was wrong.
  double rmsRoot = 0, rmsPosed = 0;
  for (std::size_t i = 0; i < root.size(); ++i)
    rmsRoot += root.frameDataRms[i], rmsPosed += posed.frameDataRms[i];
  EXPECT_LT(rmsPosed, rmsRoot);
}

}  // namespace
}  // namespace s4d::fit
