#include "core/eval/joint_metrics.h"

#include <algorithm>
#include <numeric>
#include <string>

#include "core/base/error.h"
#include "core/body/lbs.h"

namespace s4d::eval {
namespace {

void checkShapes(const Eigen::Ref<const PointRows>& a, const Eigen::Ref<const PointRows>& b,
                 const char* what) {
  if (a.rows() != b.rows() || a.rows() == 0)
    throw InvalidArgument(std::string(what) + ": predicted has " + std::to_string(a.rows()) +
                          " points, ground truth " + std::to_string(b.rows()));
}

void checkRoot(const Eigen::Ref<const PointRows>& a, int root) {
  if (root < 0 || root >= a.rows())
    throw InvalidArgument("joint metrics: root joint " + std::to_string(root) + " out of range");
}

double meanRowDistance(const PointRows& difference) {
  return difference.rowwise().norm().mean();
}

double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

}  // namespace

double mpjpeFrame(const Eigen::Ref<const PointRows>& predicted,
                  const Eigen::Ref<const PointRows>& truth, const JointMetricOptions& o) {
  checkShapes(predicted, truth, "MPJPE");
  checkRoot(predicted, o.rootJoint);
  const PointRows d = (predicted.rowwise() - predicted.row(o.rootJoint)) -
                      (truth.rowwise() - truth.row(o.rootJoint));
  return o.unitScale * meanRowDistance(d);
}

double paMpjpeFrame(const Eigen::Ref<const PointRows>& predicted,
                    const Eigen::Ref<const PointRows>& truth, const JointMetricOptions& o) {
  checkShapes(predicted, truth, "PA-MPJPE");
  const Similarity3 s = umeyamaAlignment(predicted, truth, true);
  const PointRows aligned =
      (s.scale * (predicted * s.rotation.transpose())).rowwise() + s.translation.transpose();
  return o.unitScale * meanRowDistance(aligned - truth);
}

double globalMpjpeFrame(const Eigen::Ref<const PointRows>& predicted,
                        const Eigen::Ref<const PointRows>& truth, const JointMetricOptions& o) {
  checkShapes(predicted, truth, "G-MPJPE");
  return o.unitScale * meanRowDistance(predicted - truth);
}

double pveFrame(const Eigen::Ref<const PointRows>& predictedVertices,
                const Eigen::Ref<const PointRows>& truthVertices,
                const Eigen::Vector3d& predictedRoot, const Eigen::Vector3d& truthRoot,
                const JointMetricOptions& o) {
  checkShapes(predictedVertices, truthVertices, "PVE");
  const Eigen::RowVector3d shift = (truthRoot - predictedRoot).transpose();
  return o.unitScale * meanRowDistance((predictedVertices.rowwise() + shift) - truthVertices);
}

BodyErrors compareJointSequences(const std::vector<JointMatrix>& predicted,
                                 const std::vector<JointMatrix>& truth, const JointMetricOptions& o,
                                 const std::vector<VertexMatrix>* predictedVertices,
                                 const std::vector<VertexMatrix>* truthVertices) {
  if (predicted.size() != truth.size() || predicted.empty())
    throw InvalidArgument("body errors: " + std::to_string(predicted.size()) +
                          " predicted frames but " + std::to_string(truth.size()) +
                          " ground-truth frames");
  const bool withVertices = predictedVertices && truthVertices;
  if (withVertices &&
      (predictedVertices->size() != predicted.size() || truthVertices->size() != truth.size()))
    throw InvalidArgument("body errors: vertex frames differ from joint frames");
  BodyErrors e;
  const std::size_t n = predicted.size();
  e.mpjpe.resize(n);
  e.paMpjpe.resize(n);
  e.globalMpjpe.resize(n);
  if (withVertices) e.pve.resize(n);
  for (std::size_t f = 0; f < n; ++f) {
    e.mpjpe[f] = mpjpeFrame(predicted[f], truth[f], o);
    e.paMpjpe[f] = paMpjpeFrame(predicted[f], truth[f], o);
    e.globalMpjpe[f] = globalMpjpeFrame(predicted[f], truth[f], o);
    if (withVertices)
      e.pve[f] = pveFrame((*predictedVertices)[f], (*truthVertices)[f],
                          predicted[f].row(o.rootJoint).transpose(),
                          truth[f].row(o.rootJoint).transpose(), o);
  }
  auto prepared = [&](const JointMatrix& j) -> JointMatrix {
    if (!o.accelRootRelative) return j;
    return j.rowwise() - j.row(o.rootJoint);
  };
  for (std::size_t f = 1; f + 1 < n; ++f) {
    const JointMatrix ap =
        prepared(predicted[f - 1]) - 2 * prepared(predicted[f]) + prepared(predicted[f + 1]);
    const JointMatrix at = prepared(truth[f - 1]) - 2 * prepared(truth[f]) + prepared(truth[f + 1]);
    e.accel.push_back(o.unitScale * (ap - at).rowwise().norm().mean());
  }
  e.meanMpjpe = mean(e.mpjpe);
  e.meanPaMpjpe = mean(e.paMpjpe);
  e.meanGlobalMpjpe = mean(e.globalMpjpe);
  e.meanPve = mean(e.pve);
  e.meanAccel = mean(e.accel);
  return e;
}

namespace {

SmplMotion slice(const SmplMotion& m, std::size_t begin, std::size_t end) {
  SmplMotion s;
  s.betas = m.betas;
  s.gender = m.gender;
  s.poses.assign(m.poses.begin() + static_cast<long>(begin),
                 m.poses.begin() + static_cast<long>(end));
  s.trans.assign(m.trans.begin() + static_cast<long>(begin),
                 m.trans.begin() + static_cast<long>(end));
  return s;
}

}  // namespace

BodyErrors compareMotions(const BodyModel& model, const SmplMotion& predicted,
                          const SmplMotion& truth, bool withVertices, const JointMetricOptions& o) {
  if (predicted.size() != truth.size() || predicted.trans.size() != predicted.size() ||
      truth.trans.size() != truth.size())
    throw InvalidArgument("body errors: motions of " + std::to_string(predicted.size()) + " and " +
                          std::to_string(truth.size()) + " frames (poses and trans must agree)");
  if (!withVertices) {
    LbsOptions lbs;
    lbs.withVertices = false;
    const MotionMeshes p = evaluateMotion(model, predicted, lbs);
    const MotionMeshes t = evaluateMotion(model, truth, lbs);
    return compareJointSequences(p.joints, t.joints, o);
  }
  // Vertices: chunks bound the memory; joints are kept for the whole motion (cheap) so the
  // acceleration error spans chunk borders.
  constexpr std::size_t kChunk = 64;
  std::vector<JointMatrix> pj, tj;
  std::vector<double> pve;
  pj.reserve(predicted.size());
  tj.reserve(truth.size());
  LbsOptions lbs;
  for (std::size_t b = 0; b < predicted.size(); b += kChunk) {
    const std::size_t e = std::min(predicted.size(), b + kChunk);
    const MotionMeshes p = evaluateMotion(model, slice(predicted, b, e), lbs);
    const MotionMeshes t = evaluateMotion(model, slice(truth, b, e), lbs);
    for (std::size_t f = 0; f < e - b; ++f) {
      pve.push_back(pveFrame(p.vertices[f], t.vertices[f], p.joints[f].row(o.rootJoint).transpose(),
                             t.joints[f].row(o.rootJoint).transpose(), o));
      pj.push_back(p.joints[f]);
      tj.push_back(t.joints[f]);
    }
  }
  BodyErrors errors = compareJointSequences(pj, tj, o);
  errors.pve = std::move(pve);
  errors.meanPve = mean(errors.pve);
  return errors;
}

}  // namespace s4d::eval
