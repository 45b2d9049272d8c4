#include "core/synth/performer_body.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

namespace s4d::synth {

PerformerBody::PerformerBody(const BodyModel& model, const std::array<double, 10>& betas,
                             const PerformerScript& script, const Scene& scene, int threads)
    : model_(model), script_(script), betas_(betas), shaped_(shapeBody(model, betas)) {
  restPelvis_ = shaped_.joints.row(0).transpose();
  // Foot vertices: those skinned mostly to the ankles and feet (SMPL joints 7, 8, 10, 11).
  const auto& offsets = model.skinOffsets();
  const auto& entries = model.skinEntries();
  for (int v = 0; v < model.vertexCount(); ++v) {
    int best = -1;
    double w = -1;
    for (int e = offsets[v]; e < offsets[v + 1]; ++e)
      if (entries[e].weight > w) {
        w = entries[e].weight;
        best = entries[e].index;
      }
    if (best == 7 || best == 8 || best == 10 || best == 11) footVertices_.push_back(v);
  }
  const auto n = static_cast<std::size_t>(std::ceil(script.duration() * kGridRate)) + 2;
  zGrid_.assign(n, 0.0);
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t k = next++; k < n; k = next++) {
      const double t = k / kGridRate;
      const TrueBodyFrame f = unsolved(t);
      // Only the foot vertices are skinned here (the full mesh is not needed for contact).
      const JointTransforms tr = poseJoints(model_, shaped_.joints, f.pose, f.trans);
      const Eigen::Matrix<double, 207, 1> feat = poseFeatures(f.pose);
      double gap = std::numeric_limits<double>::infinity();
      for (const int v : footVertices_) {
        Eigen::Vector3d rest = shaped_.vertices.row(v).transpose();
        for (int c = 0; c < 3; ++c) rest[c] += model_.posedirs().row(3 * v + c).dot(feat);
        Eigen::Vector3d p = Eigen::Vector3d::Zero();
        for (int e = model_.skinOffsets()[v]; e < model_.skinOffsets()[v + 1]; ++e) {
          const auto& w = model_.skinEntries()[e];
          p += w.weight *
               (tr.rotation[w.index] * (rest - tr.restJoint[w.index]) + tr.position[w.index]);
        }
        // The pose is evaluated with the pelvis at z = 0, so the search for the surface
        // starts at a fixed world height above every walkable surface: a ray starting
        // inside a stair block sees no surface and the body would sink into the stairs.
        const double support = scene.heightAt(p.x(), p.y());
        gap = std::min(gap, p.z() - support);
      }
      if (!std::isfinite(gap)) gap = 0;
      zGrid_[k] = f.trans.z() - gap;  // on the support; a jump's lift is added in at()
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < std::max(1, threads); ++i) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
}

TrueBodyFrame PerformerBody::unsolved(double t) const {
  const PerformerState st = script_.at(t);
  TrueBodyFrame f;
  f.pose = st.bodyPose;
  const Eigen::Vector3d root = rootAxisAngle(st.heading, st.lean);
  for (int c = 0; c < 3; ++c) f.pose[c] = root[c];
  // The root turns about J0, so the pelvis lands at J0 + trans: put it over pelvisXY.
  f.trans = Eigen::Vector3d(st.pelvisXY.x(), st.pelvisXY.y(), 0.0) - restPelvis_;
  return f;
}

TrueBodyFrame PerformerBody::at(double t) const {
  TrueBodyFrame f = unsolved(t);
  const double x = std::clamp(t * kGridRate, 0.0, static_cast<double>(zGrid_.size() - 1));
  const auto i = std::min(static_cast<std::size_t>(x), zGrid_.size() - 2);
  const double w = x - i;
  // Where the support steps (a foot crossing a stair edge between grid points) the higher
  // neighbour holds: a linear blend would sink the foot into the step for an instant.
  const double z0 = zGrid_[i], z1 = zGrid_[i + 1];
  const double support = std::abs(z1 - z0) > kStepJump ? std::max(z0, z1) : z0 * (1 - w) + z1 * w;
  f.trans.z() = support + script_.at(t).lift;
  return f;
}

std::vector<VertexMatrix> PerformerBody::evaluateVertices(const std::vector<double>& times,
                                                          int threads) const {
  SmplMotion motion;
  motion.betas = betas_;
  for (const double t : times) {
    const TrueBodyFrame f = at(t);
    motion.poses.push_back(f.pose);
    motion.trans.push_back(f.trans);
  }
  LbsOptions o;
  o.threads = std::max(1, threads);
  o.batchFrames = 16;
  return evaluateMotion(model_, motion, o).vertices;
}

BodyFrame PerformerBody::evaluate(double t, bool withVertices) const {
  const TrueBodyFrame f = at(t);
  return evaluateFrame(model_, shaped_, f.pose, f.trans, withVertices);
}

}  // namespace s4d::synth
