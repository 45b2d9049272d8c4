#include "core/export/motion_eval.h"

#include <algorithm>
#include <unordered_map>

#include "core/base/error.h"
#include "core/body/lbs.h"

namespace s4d {
namespace {

SmplMotion select(const SmplMotion& m, const std::vector<std::size_t>& rows) {
  SmplMotion out;
  out.betas = m.betas;
  out.gender = m.gender;
  out.framerate = m.framerate;
  out.poses.reserve(rows.size());
  out.trans.reserve(rows.size());
  for (const std::size_t r : rows) {
    out.poses.push_back(m.poses[r]);
    out.trans.push_back(m.trans[r]);
  }
  return out;
}

std::vector<JointMatrix> jointsOf(const BodyModel& model, const SmplMotion& m, JobContext* job) {
  LbsOptions o;
  o.withVertices = false;
  return evaluateMotion(model, m, o, job).joints;
}

}  // namespace

FramePairs pairMotionFrames(const FramedMotion& estimate, const FramedMotion& reference) {
  FramePairs p;
  const bool byId = !estimate.frameIds.empty() && !reference.frameIds.empty();
  if (!byId) {
    const std::size_t n = std::min(estimate.motion.size(), reference.motion.size());
    for (std::size_t i = 0; i < n; ++i) {
      p.estimate.push_back(i);
      p.reference.push_back(i);
    }
    return p;
  }
  std::unordered_map<std::int64_t, std::size_t> refRow;
  for (std::size_t i = 0; i < reference.frameIds.size() && i < reference.motion.size(); ++i)
    refRow.emplace(reference.frameIds[i], i);
  for (std::size_t i = 0; i < estimate.frameIds.size() && i < estimate.motion.size(); ++i) {
    const auto it = refRow.find(estimate.frameIds[i]);
    if (it == refRow.end()) continue;
    p.estimate.push_back(i);
    p.reference.push_back(it->second);
  }
  return p;
}

Trajectory pelvisTrajectory(const SmplMotion& motion, const std::vector<JointMatrix>& joints) {
  Trajectory t(joints.size());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    t[i].time = motion.framerate > 0 ? double(i) / motion.framerate : double(i);
    t[i].translation = joints[i].row(0).transpose();
    const SmplPose& p = motion.poses[i];
    t[i].rotation = Eigen::Quaterniond(rodrigues(Eigen::Vector3d(p[0], p[1], p[2])));
    t[i].frameId = static_cast<int>(i);
  }
  return t;
}

MotionEvalResult evaluateMotion(const BodyModel& model, const FramedMotion& estimate,
                                const FramedMotion& reference, const MotionEvalOptions& options,
                                JobContext* job) {
  NullJobContext none;
  JobContext& j = job ? *job : none;
  MotionEvalResult r;
  r.estimateFrames = estimate.motion.size();
  r.referenceFrames = reference.motion.size();
  const FramePairs pairs = pairMotionFrames(estimate, reference);
  if (pairs.estimate.size() < 3) {
    throw InvalidArgument("only " + std::to_string(pairs.estimate.size()) +
                          " frames of the estimate (" + estimate.source +
                          ") pair with the reference (" + reference.source +
                          "); at least 3 are needed");
  }
  for (const std::size_t i : pairs.reference) {
    r.frameIds.push_back(reference.frameIds.empty() ? std::int64_t(i) : reference.frameIds[i]);
  }
  const SmplMotion est = select(estimate.motion, pairs.estimate);
  SmplMotion ref = select(reference.motion, pairs.reference);
  // Paired frames share the reference's clock, so RPE deltas mean the same time in both.
  ref.framerate = reference.motion.framerate > 0 ? reference.motion.framerate : est.framerate;
  SubJobContext poseEst(j, 0.0, 0.45), poseRef(j, 0.45, 0.9);
  std::vector<JointMatrix> estJoints = jointsOf(model, est, &poseEst);
  const std::vector<JointMatrix> refJoints = jointsOf(model, ref, &poseRef);

  Trajectory estTraj = pelvisTrajectory(est, estJoints);
  const Trajectory refTraj = pelvisTrajectory(ref, refJoints);
  for (std::size_t i = 0; i < estTraj.size(); ++i) estTraj[i].time = refTraj[i].time;
  eval::ApeOptions ape;
  ape.alignment.mode = options.alignment;
  r.ate = eval::computeApe(refTraj, estTraj, ape);
  r.alignment = r.ate.alignment;
  eval::RpeOptions rpe;
  rpe.delta = options.rpeDelta;
  rpe.alignment.mode = options.alignment;
  r.rpe = eval::computeRpe(refTraj, estTraj, rpe);

  for (JointMatrix& m : estJoints) {
    for (int k = 0; k < m.rows(); ++k)
      m.row(k) = r.alignment.apply(m.row(k).transpose()).transpose();
  }
  j.reportProgress(0.95, "joint errors");
  r.body = eval::compareJointSequences(estJoints, refJoints);
  r.mpjpe = eval::computeStatistics(r.body.mpjpe);
  r.paMpjpe = eval::computeStatistics(r.body.paMpjpe);
  r.globalMpjpe = eval::computeStatistics(r.body.globalMpjpe);
  j.reportProgress(1.0, "evaluated");
  return r;
}

}  // namespace s4d
