#include "core/mocap/bvh_to_smpl.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/SVD>

#include "core/base/error.h"
#include "core/body/lbs.h"
#include "core/body/procedural_body.h"

namespace s4d::mocap {

namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

// A bone of SMPL joint j: to a driven descendant reached through undriven joints only.
struct Bone {
  int child = 0;  // SMPL joint
  Vector3d smpl;  // SMPL rest vector (unit)
};

struct JointPlan {
  std::vector<Bone> bones;
  Matrix3d restAlignment = Matrix3d::Identity();  // C_j
};

Matrix3d shortestTurn(const Vector3d& from, const Vector3d& to) {
  return Quaterniond::FromTwoVectors(from, to).toRotationMatrix();
}

// Least-squares rotation R with R * from[k] ~ to[k] (Kabsch, proper rotation).
Matrix3d fitRotation(const std::vector<Vector3d>& from, const std::vector<Vector3d>& to) {
  Matrix3d h = Matrix3d::Zero();
  for (std::size_t k = 0; k < from.size(); ++k) h += from[k] * to[k].transpose();
  Eigen::JacobiSVD<Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3d d = Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixV() * d * svd.matrixU().transpose();
}

// BVH joint positions with every rotation zero (the rest pose), in BVH units.
std::vector<Vector3d> restPositions(const BvhMotion& motion) {
  std::vector<Vector3d> p(motion.joints.size());
  for (std::size_t i = 0; i < motion.joints.size(); ++i) {
    const BvhJoint& j = motion.joints[i];
    p[i] = (j.parent < 0 ? Vector3d::Zero() : p[std::size_t(j.parent)]) + j.offset;
  }
  return p;
}

bool drives(const SmplJointMap& map, int j) {
  return map.bvhJoint[j] >= 0;
}

void collectBones(const std::array<int, 24>& parents, const SmplJointMap& map, int j, int node,
                  std::vector<int>& out) {
  for (int c = node + 1; c < kSmplJointCount; ++c) {
    if (parents[c] != node) continue;
    if (drives(map, c))
      out.push_back(c);
    else
      collectBones(parents, map, j, c, out);
  }
}

double legLength(const std::vector<Vector3d>& p, const SmplJointMap& map) {
  double sum = 0;
  for (const auto& [hip, knee, ankle] : {std::array<int, 3>{1, 4, 7}, {2, 5, 8}})
    sum += (p[map.bvhJoint[knee]] - p[map.bvhJoint[hip]]).norm() +
           (p[map.bvhJoint[ankle]] - p[map.bvhJoint[knee]]).norm();
  return sum / 2;
}

}  // namespace

BvhToSmplResult convertBvhToSmpl(const BvhMotion& motion, const std::string& source,
                                 const BvhToSmplOptions& options, JobContext* job) {
  if (!(options.unitScale >= 0) || !std::isfinite(options.unitScale))
    throw InvalidArgument("bvh2smpl: unitScale must be >= 0 (0 = from the skeleton)");
  const bool zeroBetas =
      std::all_of(options.betas.begin(), options.betas.end(), [](double b) { return b == 0; });
  if (!options.model && !zeroBetas)
    throw InvalidArgument("bvh2smpl: betas need a body model (the template has none)");
  if (motion.frameCount <= 0) throw FormatError(source, "the BVH motion has no frames");
  if (!(motion.frameTime > 0) || !std::isfinite(motion.frameTime))
    throw FormatError(source, "Frame Time must be a positive number of seconds");

  BvhToSmplResult result;
  result.map = mapBvhToSmpl(motion, source);
  const SmplJointMap& map = result.map;

  // SMPL rest joints (Y-up template frame, metres) and the tree.
  JointMatrix rest;
  std::array<int, 24> parents{};
  if (options.model) {
    rest = shapeBody(*options.model, options.betas).joints;
    parents = options.model->parents();
  } else {
    rest = proceduralTemplateJoints();
    parents = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21};
  }
  auto restJoint = [&](int j) { return Vector3d(rest.row(j).transpose()); };

  const std::vector<Vector3d> bvhRest = restPositions(motion);
  result.unitScale = options.unitScale;
  if (result.unitScale == 0) {
    double smplLeg = 0;
    for (const auto& [hip, knee, ankle] : {std::array<int, 3>{1, 4, 7}, {2, 5, 8}})
      smplLeg += ((restJoint(knee) - restJoint(hip)).norm() +
                  (restJoint(ankle) - restJoint(knee)).norm()) /
                 2;
    const double bvhLeg = legLength(bvhRest, map);
    if (!(bvhLeg > 0)) throw FormatError(source, "the BVH legs have zero length");
    result.unitScale = smplLeg / bvhLeg;
  }

  // Per joint: its bones and the fixed rest alignment C_j.
  std::array<JointPlan, 24> plan;
  for (int j = 0; j < kSmplJointCount; ++j) {
    if (!drives(map, j)) continue;
    std::vector<int> children;
    collectBones(parents, map, j, j, children);
    std::vector<Vector3d> from, to;
    for (const int c : children) {
      const Vector3d s = restJoint(c) - restJoint(j);
      const Vector3d b = bvhRest[map.bvhJoint[c]] - bvhRest[map.bvhJoint[j]];
      // Zero-length bones (CMU collars at the spine) give no direction.
      if (s.norm() < 1e-6 || b.norm() * result.unitScale < 1e-6) continue;
      plan[j].bones.push_back({c, s.normalized()});
      from.push_back(s.normalized());
      to.push_back(b.normalized());
    }
    // Bones that leave the BVH joint in one direction (MocapBank's neck and collars all
    // start at the same point) fix no twist: keep the first (the chain towards the head).
    bool spread = false;
    for (std::size_t a = 0; a < to.size(); ++a)
      for (std::size_t c = a + 1; c < to.size(); ++c) spread |= to[a].dot(to[c]) < std::cos(0.2);
    if (!spread && from.size() > 1) {
      plan[j].bones.resize(1);
      from.resize(1);
      to.resize(1);
    }
    if (from.size() == 1) {
      plan[j].restAlignment = shortestTurn(from[0], to[0]);
    } else if (from.size() > 1) {
      plan[j].restAlignment = fitRotation(from, to);
    } else {
      // A leaf (head, toes, hand tips): it keeps its driven ancestor's alignment.
      for (int a = parents[j]; a >= 0; a = parents[a])
        if (drives(map, a)) {
          plan[j].restAlignment = plan[a].restAlignment;
          break;
        }
    }
  }

  const Matrix3d up = options.yUpToZUp
                          ? Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX()).toRotationMatrix()
                          : Matrix3d::Identity();
  SmplMotion& out = result.motion;
  const auto n = std::size_t(motion.frameCount);
  out.poses.resize(n);
  out.trans.resize(n);
  out.times.resize(n);
  out.betas = options.betas;
  out.framerate = 1.0 / motion.frameTime;
  const Vector3d restPelvis = restJoint(0);

  BvhPose pose;
  std::array<Matrix3d, 24> global;
  std::vector<Vector3d> from, to;
  for (std::size_t f = 0; f < n; ++f) {
    if (job && f % 256 == 0) {
      job->throwIfCancelled();
      job->reportProgress(double(f) / double(n), "converting BVH to SMPL");
    }
    computeBvhPose(motion, int(f), pose);
    for (int j = 0; j < kSmplJointCount; ++j) {
      if (!drives(map, j)) {
        global[j] = global[parents[j]];
        continue;
      }
      const int b = map.bvhJoint[j];
      Matrix3d g = pose.rotations[b].toRotationMatrix() * plan[j].restAlignment;
      const auto& bones = plan[j].bones;
      if (bones.size() == 1) {
        const Vector3d now = pose.positions[map.bvhJoint[bones[0].child]] - pose.positions[b];
        if (now.norm() > 1e-12) g = shortestTurn(g * bones[0].smpl, now.normalized()) * g;
      } else if (bones.size() > 1) {
        from.clear(), to.clear();
        for (const Bone& bone : bones) {
          const Vector3d now = pose.positions[map.bvhJoint[bone.child]] - pose.positions[b];
          if (now.norm() < 1e-12) continue;
          from.push_back(bone.smpl);
          to.push_back(now.normalized());
        }
        if (from.size() > 1) g = fitRotation(from, to);
      }
      global[j] = g;
    }
    SmplPose& p = out.poses[f];
    for (int j = 0; j < kSmplJointCount; ++j) {
      const Matrix3d local =
          j == 0 ? Matrix3d(up * global[0]) : Matrix3d(global[parents[j]].transpose() * global[j]);
      const Eigen::AngleAxisd aa(local);
      const Vector3d v = aa.axis() * aa.angle();
      for (int k = 0; k < 3; ++k) p[3 * j + k] = std::isfinite(v[k]) ? v[k] : 0.0;
    }
    out.trans[f] = up * pose.positions[map.bvhJoint[0]] * result.unitScale - restPelvis;
    out.times[f] = double(f) * motion.frameTime;
  }
  if (job) job->reportProgress(1.0, "converting BVH to SMPL");
  return result;
}

}  // namespace s4d::mocap
