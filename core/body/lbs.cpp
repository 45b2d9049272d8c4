// SMPL forward kinematics and linear blend skinning (see lbs.h for the equations).
#include "core/body/lbs.h"

#include <algorithm>
#include <atomic>
#include <thread>

#include "core/base/error.h"
#include "core/body/pose_blend.h"

namespace s4d {

ShapedBody shapeBody(const BodyModel& model, const std::array<double, 10>& betas) {
  const Eigen::Map<const Eigen::Matrix<double, 10, 1>> b(betas.data());
  ShapedBody out;
  out.vertices = model.vTemplate();
  const Eigen::VectorXd offsets = model.shapedirs() * b;
  Eigen::Map<Eigen::VectorXd>(out.vertices.data(), out.vertices.size()) += offsets;
  for (int j = 0; j < BodyModel::kJoints; ++j) {
    Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
    for (const auto& e : model.regressorRow(j)) sum += e.weight * out.vertices.row(e.index);
    out.joints.row(j) = sum;
  }
  return out;
}

Eigen::Matrix3d rodrigues(const Eigen::Vector3d& r) {
  const double theta = r.norm();
  Eigen::Matrix3d k;
  k << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  if (theta < 1e-12) return Eigen::Matrix3d::Identity() + k;
  k /= theta;
  return Eigen::Matrix3d::Identity() + std::sin(theta) * k + (1 - std::cos(theta)) * k * k;
}

Eigen::Isometry3d JointTransforms::skinningTransform(int j) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation[j];
  t.translation() = position[j] - rotation[j] * restJoint[j];
  return t;
}

JointTransforms poseJoints(const BodyModel& model, const JointMatrix& restJoints,
                           const SmplPose& pose, const Eigen::Vector3d& trans) {
  JointTransforms t;
  const auto& parents = model.parents();
  for (int j = 0; j < BodyModel::kJoints; ++j) {
    const Eigen::Matrix3d local =
        rodrigues(Eigen::Vector3d(pose[3 * j], pose[3 * j + 1], pose[3 * j + 2]));
    t.restJoint[j] = restJoints.row(j).transpose();
    if (j == 0) {
      t.rotation[0] = local;
      t.position[0] = t.restJoint[0] + trans;
    } else {
      const int p = parents[j];
      t.rotation[j] = t.rotation[p] * local;
      t.position[j] = t.position[p] + t.rotation[p] * (t.restJoint[j] - t.restJoint[p]);
    }
  }
  return t;
}

Eigen::Matrix<double, 207, 1> poseFeatures(const SmplPose& pose) {
  Eigen::Matrix<double, 207, 1> f;
  for (int j = 1; j < BodyModel::kJoints; ++j) {
    const Eigen::Matrix3d r =
        rodrigues(Eigen::Vector3d(pose[3 * j], pose[3 * j + 1], pose[3 * j + 2])) -
        Eigen::Matrix3d::Identity();
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) f[9 * (j - 1) + 3 * a + b] = r(a, b);
  }
  return f;
}

namespace {

// v = sum_j w_j * (R_j (v_posed - J_j) + p_j): the blended 3x4 matrix applied per vertex.
void skin(const BodyModel& model, const ShapedBody& shaped, const double* poseOffsets,
          const JointTransforms& t, VertexMatrix& out) {
  Eigen::Matrix<double, 3, 4> a[BodyModel::kJoints];
  for (int j = 0; j < BodyModel::kJoints; ++j) {
    a[j].leftCols<3>() = t.rotation[j];
    a[j].col(3) = t.position[j] - t.rotation[j] * t.restJoint[j];
  }
  const Eigen::Index V = shaped.vertices.rows();
  out.resize(V, 3);
  const auto& entries = model.skinEntries();
  const auto& offsets = model.skinOffsets();
  for (Eigen::Index v = 0; v < V; ++v) {
    Eigen::Matrix<double, 3, 4> m = Eigen::Matrix<double, 3, 4>::Zero();
    for (int e = offsets[v]; e < offsets[v + 1]; ++e) m += entries[e].weight * a[entries[e].index];
    Eigen::Vector3d p = shaped.vertices.row(v).transpose();
    if (poseOffsets) p += Eigen::Map<const Eigen::Vector3d>(poseOffsets + 3 * v);
    out.row(v) = (m.leftCols<3>() * p + m.col(3)).transpose();
  }
}

JointMatrix jointPositions(const JointTransforms& t) {
  JointMatrix j;
  for (int i = 0; i < BodyModel::kJoints; ++i) j.row(i) = t.position[i].transpose();
  return j;
}

}  // namespace

BodyFrame evaluateFrame(const BodyModel& model, const ShapedBody& shaped, const SmplPose& pose,
                        const Eigen::Vector3d& trans, bool withVertices) {
  BodyFrame frame;
  frame.transforms = poseJoints(model, shaped.joints, pose, trans);
  frame.joints = jointPositions(frame.transforms);
  if (withVertices) {
    double features[kPoseFeatureStride] = {};
    Eigen::Map<Eigen::Matrix<double, 207, 1>> featureView(features);
    featureView = poseFeatures(pose);
    std::vector<double> offsets(std::size_t(3) * model.vertexCount());
    poseBlendOffsets(model.posedirsPadded(), 3 * model.vertexCount(), features, 1, offsets.data());
    skin(model, shaped, offsets.data(), frame.transforms, frame.vertices);
  }
  return frame;
}

void forEachBodyFrame(const BodyModel& model, const SmplMotion& motion, const LbsOptions& options,
                      const BodyFrameSink& sink, JobContext* job) {
  const std::size_t n = motion.poses.size();
  if (motion.trans.size() != n)
    throw InvalidArgument("evaluateMotion: " + std::to_string(n) + " poses but " +
                          std::to_string(motion.trans.size()) + " translations");
  const ShapedBody shaped = shapeBody(model, motion.betas);
  const std::size_t batch = static_cast<std::size_t>(std::max(1, options.batchFrames));
  std::atomic<bool> stop{false};

  auto work = [&](std::size_t begin, std::size_t end) {
    const Eigen::Index rows = 3 * Eigen::Index(model.vertexCount());
    std::vector<double> features, offsets;
    VertexMatrix vertices;
    for (std::size_t b0 = begin; b0 < end && !stop.load(std::memory_order_relaxed); b0 += batch) {
      const std::size_t b1 = std::min(end, b0 + batch);
      if (options.withVertices) {
        features.assign((b1 - b0) * kPoseFeatureStride, 0.0);
        for (std::size_t f = b0; f < b1; ++f) {
          Eigen::Map<Eigen::Matrix<double, 207, 1>> column(
              &features[(f - b0) * kPoseFeatureStride]);
          column = poseFeatures(motion.poses[f]);
        }
        offsets.resize((b1 - b0) * rows);
        // One product for the whole batch.
        poseBlendOffsets(model.posedirsPadded(), rows, features.data(), int(b1 - b0),
                         offsets.data(), options.simd);
      }
      for (std::size_t f = b0; f < b1; ++f) {
        const JointTransforms t =
            poseJoints(model, shaped.joints, motion.poses[f], motion.trans[f]);
        if (options.withVertices) skin(model, shaped, &offsets[(f - b0) * rows], t, vertices);
        sink(f, jointPositions(t), vertices);
      }
      if (job && job->isCancelled()) stop = true;
    }
  };

  const std::size_t threads =
      std::clamp<std::size_t>(static_cast<std::size_t>(std::max(1, options.threads)), 1,
                              std::max<std::size_t>(1, (n + batch - 1) / batch));
  if (threads == 1) {
    for (std::size_t b0 = 0; b0 < n; b0 += batch) {
      work(b0, std::min(n, b0 + batch));
      if (job) {
        job->throwIfCancelled();
        job->reportProgress(double(std::min(n, b0 + batch)) / double(n), "skinning body");
      }
    }
    return;
  }
  std::vector<std::thread> pool;
  const std::size_t per = (n + threads - 1) / threads;
  for (std::size_t i = 0; i < threads; ++i)
    pool.emplace_back(work, std::min(n, i * per), std::min(n, (i + 1) * per));
  for (auto& t : pool) t.join();
  if (job) {
    job->throwIfCancelled();
    job->reportProgress(1.0, "skinning body");
  }
}

MotionMeshes evaluateMotion(const BodyModel& model, const SmplMotion& motion,
                            const LbsOptions& options, JobContext* job) {
  MotionMeshes out;
  out.joints.resize(motion.poses.size());
  if (options.withVertices) out.vertices.resize(motion.poses.size());
  forEachBodyFrame(
      model, motion, options,
      [&](std::size_t f, const JointMatrix& joints, const VertexMatrix& vertices) {
        out.joints[f] = joints;
        if (options.withVertices) out.vertices[f] = vertices;
      },
      job);
  return out;
}

void reframeRoot(const Eigen::Isometry3d& T, const Eigen::Vector3d& restPelvis,
                 Eigen::Vector3d& orientAxisAngle, Eigen::Vector3d& trans) {
  const Eigen::Matrix3d r = T.linear() * rodrigues(orientAxisAngle);
  const Eigen::AngleAxisd aa(r);
  orientAxisAngle = aa.angle() * aa.axis();
  trans = T.linear() * (restPelvis + trans) + T.translation() - restPelvis;
}

}  // namespace s4d
