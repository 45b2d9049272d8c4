#include <gtest/gtest.h>

#include "core/base/error.h"
#include "core/body/body_parts.h"
#include "core/fit/frame_geometry.h"
#include "core/fit/segment_fitter.h"
#include "fit_test_helpers.h"

namespace s4d::fit {
namespace {

using testing::jointsOf;
using testing::walkingInput;

// Mean world joint distance (m) between a result and the truth poses/trans.
double meanJointError(const FitInput& in, const FitResult& r, const std::vector<SmplPose>& poses,
                      const std::vector<Eigen::Vector3d>& trans) {
  double sum = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const JointMatrix a = jointsOf(in, r.poses[i], r.trans[i]);
    const JointMatrix b = jointsOf(in, poses[r.first + i], trans[r.first + i]);
    sum += (a - b).rowwise().norm().mean();
  }
  return sum / r.size();
}

FitOptions fastOptions() {
  FitOptions o;
  o.threads = 1;
  return o;
}

TEST(SegmentFitterToy, TruthStaysPut) {
  const FitInput in = walkingInput(20, 1.0);
  std::vector<SmplPose> poses;
  std::vector<Eigen::Vector3d> trans;
  for (const auto& f : in.frames) poses.push_back(f.imuPose), trans.push_back(f.imuTrans);
  NullJobContext job;
  const FitResult r = fitSegment(in, 0, 19, fastOptions(), job);
  ASSERT_EQ(r.size(), 20u);
  EXPECT_LT(meanJointError(in, r, poses, trans), 0.002);
  for (const double d : r.frameDataRms) EXPECT_LT(d, 0.005);
  EXPECT_GT(r.iterations, 0);
}

TEST(SegmentFitterToy, RecoversTranslationOffset) {
  FitInput in = walkingInput(20, 1.0);
  std::vector<SmplPose> poses;
  std::vector<Eigen::Vector3d> trans;
  const Eigen::Vector3d offset(0.08, -0.05, 0.03);
  for (auto& f : in.frames) {
    poses.push_back(f.imuPose);
    trans.push_back(f.imuTrans);
    f.imuTrans += offset;  // the IMU is off; the human points are true
  }
  NullJobContext job;
  const FitResult r = fitSegment(in, 0, 19, fastOptions(), job);
  for (std::size_t i = 0; i < r.size(); ++i)
    EXPECT_LT((r.trans[i] - trans[i]).norm(), 0.01) << "frame " << i;
  EXPECT_LT(meanJointError(in, r, poses, trans), 0.01);
  EXPECT_LT(r.final.meshToPoints, 0.1 * r.initial.meshToPoints);
}

TEST(SegmentFitterToy, SmoothnessReducesAccelerationOfNoisyLine) {
  FitInput in = walkingInput(40, 1.0);
  std::srand(7);
  for (auto& f : in.frames) {
    f.humanPoints.clear();  // no data: smoothness and priors only
    f.imuTrans += 0.02 * Eigen::Vector3d::Random();
  }
  FitOptions o = fastOptions();
  o.wPriorVelocity = 0;  // the noisy IMU steps would keep the noise
  o.wTrans = 100;
  o.iterations = 50;
  o.outerRounds = 1;
  NullJobContext job;
  const FitResult r = fitSegment(in, 0, 39, o, job);
  const auto accel = [](const std::vector<Eigen::Vector3d>& t) {
    double s = 0;
    for (std::size_t i = 1; i + 1 < t.size(); ++i)
      s += (t[i - 1] - 2 * t[i] + t[i + 1]).squaredNorm();
    return std::sqrt(s / (t.size() - 2));
  };
  std::vector<Eigen::Vector3d> imu;
  for (const auto& f : in.frames) imu.push_back(f.imuTrans);
  EXPECT_LT(accel(r.trans), 0.1 * accel(imu));
  EXPECT_LT(r.final.smoothTrans, 0.1 * r.initial.smoothTrans);
}

TEST(SegmentFitterToy, StableFeetOnKnownMotion) {
  // Standing still for 10 frames, then walking at 1 m/s: feet stable, then not.
  FitInput in = walkingInput(20, 1.0, 0.05);
  for (int i = 0; i < 20; ++i) in.frames[i].imuTrans.x() = i < 10 ? 0.0 : (i - 9) * 0.05;
  NullJobContext job;
  const BodyGeometry g = computeBodyGeometry(in, 0, 19, FitOptions{}, job);
  for (int i = 0; i < 9; ++i)
    for (int s = 0; s < 4; ++s) EXPECT_TRUE(g.frames[i].footStable[s]) << i << " " << s;
  for (int i = 10; i < 20; ++i)
    for (int s = 0; s < 4; ++s) EXPECT_FALSE(g.frames[i].footStable[s]) << i << " " << s;
  for (int s = 0; s < 4; ++s) EXPECT_FALSE(g.frames[0].footOffsets[s].empty());
}

TEST(SegmentFitterToy, BadRangeAndOptions) {
  const FitInput in = walkingInput(5, 1.0, 0.05);
  NullJobContext job;
  EXPECT_THROW(fitSegment(in, 3, 7, FitOptions{}, job), InvalidArgument);
  EXPECT_THROW(fitSegment(in, 3, 2, FitOptions{}, job), InvalidArgument);
  FitOptions bad;
  bad.iterations = 0;
  EXPECT_THROW(fitSegment(in, 0, 4, bad, job), InvalidArgument);
  FitInput nan = in;
  nan.frames[2].imuTrans.x() = std::nan("");
  EXPECT_THROW(fitSegment(nan, 0, 4, FitOptions{}, job), InvalidArgument);
}

TEST(SegmentFitterToy, CancelStopsTheSolve) {
  const FitInput in = walkingInput(10, 1.0, 0.05);
  CancellableJobContext job;
  job.cancel();
  EXPECT_THROW(fitSegment(in, 0, 9, FitOptions{}, job), Cancelled);
}

// Cancels once `after` progress reports have arrived (inside the Ceres iterations).
class CancelAfter : public JobContext {
 public:
  explicit CancelAfter(int after) : after_(after) {}
  void reportProgress(double, std::string_view stage) override {
    ++reports_;
    if (stage == "fitting") ++fitting_;
  }
  bool isCancelled() const override { return reports_ >= after_; }
  int fitting() const { return fitting_; }

 private:
  int after_, reports_ = 0, fitting_ = 0;
};

TEST(SegmentFitterToy, CancelDuringIterations) {
  const FitInput in = walkingInput(10, 1.0, 0.05);
  CancelAfter job(12);  // 10 geometry reports, then two iterations
  EXPECT_THROW(fitSegment(in, 0, 9, FitOptions{}, job), Cancelled);
  EXPECT_GE(job.fitting(), 1);
}

// The penetration hinge (w_penetration) and the lift after the solve (lift_sunk_feet): a body
// walking 3 cm under a flat floor, with no human points and no stable feet (1 m/s), is pushed
// up onto the floor by either and stays sunk with neither.
TEST(SegmentFitterToy, PenetrationHingeLiftsSunkFeet) {
  FitInput in = walkingInput(12, 1.0, 0.05);
  std::vector<Eigen::Vector3f> floor;
  for (int i = -40; i <= 80; ++i)
    for (int j = -40; j <= 40; ++j) floor.emplace_back(0.025f * i, 0.025f * j, 0.0f);
  in.scene = std::make_shared<const SceneIndex>(std::move(floor));
  const FootVertexSets feet = findFootVertices(*in.model);
  const ShapedBody shaped = shapeBody(*in.model, in.betas);
  const auto lowest = [&](const SmplPose& pose, const Eigen::Vector3d& t) {
    const BodyFrame b = evaluateFrame(*in.model, shaped, pose, t, true);
    double z = 1e9;
    for (const auto* set : {&feet.leftHeel, &feet.leftToe, &feet.rightHeel, &feet.rightToe})
      for (const int v : *set) z = std::min(z, b.vertices(v, 2));
    return z;
  };
  const double lift = lowest(in.frames[0].imuPose, in.frames[0].imuTrans);
  for (auto& f : in.frames) {
    f.humanPoints.clear();
    f.imuTrans.z() -= lift + 0.03;  // lowest foot vertex 3 cm under z = 0
  }
  NullJobContext job;
  FitOptions o;
  o.poseMode = 0;
  o.initFromPoints = 0;
  const auto meanLowest = [&](const FitResult& r) {
    double sum = 0;
    for (std::size_t i = 0; i < r.size(); ++i) sum += lowest(r.poses[i], r.trans[i]);
    return sum / r.size();
  };
  o.liftSunkFeet = 0;
  o.wPenetration = 0;
  const FitResult sunk = fitSegment(in, 0, 11, o, job);
  EXPECT_NEAR(meanLowest(sunk), -0.03, 0.005);
  o.wPenetration = 10;
  EXPECT_NEAR(meanLowest(fitSegment(in, 0, 11, o, job)), 0.0, 0.005);
  // The lift after the solve (the default) raises each frame out of the floor instead, and
  // changes nothing else: the same pose and horizontal position as the sunk fit.
  o.wPenetration = 0;
  o.liftSunkFeet = 1;
  const FitResult lifted = fitSegment(in, 0, 11, o, job);
  EXPECT_NEAR(meanLowest(lifted), 0.0, 0.002);
  for (std::size_t i = 0; i < lifted.size(); ++i) {
    for (int k = 0; k < 72; ++k) EXPECT_NEAR(lifted.poses[i][k], sunk.poses[i][k], 1e-9);
    EXPECT_NEAR(lifted.trans[i].x(), sunk.trans[i].x(), 1e-9);
    EXPECT_NEAR(lifted.trans[i].y(), sunk.trans[i].y(), 1e-9);
    EXPECT_NEAR(lifted.trans[i].z() - sunk.trans[i].z(), 0.03, 0.005);
  }
}

// The no-slip term: a standing body whose IMU translation slides at 0.1 m/s (the feet slide
// with it, 5 mm per frame: under the 0.2 m/s stable test over 3 frames) and no human points.
// Without the term the fit follows the IMU's slide (its velocity prior); with it the planted
// feet, and so the body, stay put.
TEST(SegmentFitterToy, NoSlipTermStopsASlidingPlantedFoot) {
  FitInput in = walkingInput(20, 0.0, 0.05);
  for (int i = 0; i < 20; ++i) {
    in.frames[i].imuTrans.x() = 0.1 * in.frames[i].time;
    in.frames[i].humanPoints.clear();
  }
  const FootVertexSets feet = findFootVertices(*in.model);
  const ShapedBody shaped = shapeBody(*in.model, in.betas);
  // Mean horizontal speed (m/s) of the left heel's centroid over the segment.
  const auto heelSpeed = [&](const FitResult& r) {
    const auto centre = [&](std::size_t i) {
      const BodyFrame b = evaluateFrame(*in.model, shaped, r.poses[i], r.trans[i], true);
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (const int v : feet.leftHeel) c += b.vertices.row(v).transpose();
      return Eigen::Vector3d(c / double(feet.leftHeel.size()));
    };
    const Eigen::Vector3d d = centre(r.size() - 1) - centre(0);
    return std::hypot(d.x(), d.y()) / (in.frames[r.last].time - in.frames[r.first].time);
  };
  NullJobContext job;
  FitOptions o = fastOptions();
  o.poseMode = 0;
  o.initFromPoints = 0;
  o.stableFootWindow = 3;
  o.stableFootSpeed = 0.2;
  const BodyGeometry g = computeBodyGeometry(in, 0, 19, o, job);
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(g.frames[i].footStable[0]) << i;
  o.wFootSlide = 0;
  EXPECT_NEAR(heelSpeed(fitSegment(in, 0, 19, o, job)), 0.1, 0.01);
  o.wFootSlide = 10;
  EXPECT_LT(heelSpeed(fitSegment(in, 0, 19, o, job)), 0.01);
}

}  // namespace
}  // namespace s4d::fit
