// Assembles the procedural body model: skinning weights, joint regressor, shape and pose
// blend shapes on top of the procedural surface (see procedural_body.h).
#include "core/body/procedural_body.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Dense>

#include "core/body/procedural_skeleton.h"
#include "core/body/visibility.h"

namespace s4d {
namespace {

using procedural::Bone;

constexpr int kJ = BodyModel::kJoints;
constexpr std::array<int, 24> kParents = {-1, 0, 0, 0,  1,  2,  3,  4,  5,  6,  7,  8,
                                          9,  9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21};
constexpr double kBoneSoftness = 0.012;  // metres: how far bone influence fades across gaps
constexpr int kRegressorVertices = 32;

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

// Per vertex: normalised soft weights of each bone and the vertex's t on it.
struct BoneInfluence {
  std::vector<double> weight;  // per bone
  std::vector<double> t;
};

BoneInfluence influenceOf(const Eigen::Vector3d& x) {
  const auto& bones = procedural::bones();
  BoneInfluence in{std::vector<double>(bones.size()), std::vector<double>(bones.size())};
  std::vector<double> f(bones.size());
  for (std::size_t s = 0; s < bones.size(); ++s)
    f[s] = procedural::boneField(bones[s], x, &in.t[s]);
  const double fmin = *std::min_element(f.begin(), f.end());
  double sum = 0;
  for (std::size_t s = 0; s < bones.size(); ++s) {
    const double gap = f[s] - fmin;
    in.weight[s] = gap > 10 * kBoneSoftness ? 0.0 : std::exp(-gap / kBoneSoftness);
    sum += in.weight[s];
  }
  for (auto& w : in.weight) w /= sum;
  return in;
}

// Bone s's share of a vertex at t split between its owner, its child and the owner's parent.
void splitToJoints(const Bone& b, double t, double share,
                   Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> w) {
  const double len = (b.b - b.a).norm();
  const double band = std::min(0.5 * len, 0.08);
  const double along = t * len;
  const double toChild = b.child >= 0 ? 0.5 * smoothstep((along - (len - band)) / band) : 0.0;
  const int parent = kParents[b.owner];
  const double toParent = parent >= 0 ? 0.5 * smoothstep((band - along) / band) : 0.0;
  w[b.owner] += share * (1.0 - toChild - toParent);
  if (b.child >= 0) w[b.child] += share * toChild;
  if (parent >= 0) w[parent] += share * toParent;
}

// Per-bone length scale (sigma) and radial scale (gamma) of one shape direction.
struct ShapeDirection {
  std::vector<double> sigma, gamma;
};

std::vector<ShapeDirection> shapeDirections() {
  const auto& bones = procedural::bones();
  auto is = [](const Bone& b, std::initializer_list<int> owners) {
    return std::find(owners.begin(), owners.end(), b.owner) != owners.end();
  };
  auto isHip = [](const Bone& b) { return b.owner == 0 && (b.child == 1 || b.child == 2); };
  auto isCollar = [&](const Bone& b) {
    return (b.owner == 9 && (b.child == 13 || b.child == 14)) || is(b, {13, 14});
  };
  auto isSpine = [&](const Bone& b) {
    return (b.owner == 0 && b.child == 3) || is(b, {3, 6}) || (b.owner == 9 && b.child == 12);
  };
  auto isLeg = [&](const Bone& b) { return is(b, {1, 2, 4, 5, 7, 8, 10, 11}); };
  auto isArm = [&](const Bone& b) { return is(b, {16, 17, 18, 19, 20, 21, 22, 23}); };
  std::vector<ShapeDirection> dirs(BodyModel::kBetas);
  for (auto& d : dirs) d.sigma.assign(bones.size(), 0.0), d.gamma.assign(bones.size(), 0.0);
  for (std::size_t s = 0; s < bones.size(); ++s) {
    const Bone& b = bones[s];
    if (!isHip(b) && !isCollar(b)) dirs[0].sigma[s] = 0.05;  // height
    dirs[1].gamma[s] = 0.10;                                 // girth
    if (is(b, {1, 2, 4, 5})) dirs[2].sigma[s] = 0.06;        // leg length
    if (is(b, {16, 17, 18, 19})) dirs[3].sigma[s] = 0.06;    // arm length
    if (isSpine(b)) dirs[4].gamma[s] = 0.12;                 // torso girth
    if (isLeg(b) || isArm(b)) dirs[5].gamma[s] = 0.12;       // limb girth
    if (isCollar(b)) dirs[6].sigma[s] = 0.15;                // shoulder width
    if (isHip(b)) dirs[7].sigma[s] = 0.20;                   // hip width
    if (b.owner == 0 && b.child == 3) dirs[7].gamma[s] = 0.05;
    if (is(b, {15})) dirs[8].sigma[s] = dirs[8].gamma[s] = 0.08;  // head size
    if (is(b, {12})) dirs[8].gamma[s] = 0.08;
    if (isSpine(b)) dirs[9].sigma[s] = 0.06;  // torso length
  }
  return dirs;
}

// Joint displacements of a direction: each bone's length grows by sigma, down the tree.
std::array<Eigen::Vector3d, 24> jointDisplacements(const ShapeDirection& d) {
  const auto& bones = procedural::bones();
  const JointMatrix& J = proceduralTemplateJoints();
  std::array<Eigen::Vector3d, 24> delta;
  delta[0].setZero();
  for (int j = 1; j < kJ; ++j) {
    const int p = kParents[j];
    double sigma = 0;
    for (std::size_t s = 0; s < bones.size(); ++s)
      if (bones[s].owner == p && bones[s].child == j) sigma = d.sigma[s];
    delta[j] = delta[p] + sigma * (J.row(j) - J.row(p)).transpose();
  }
  return delta;
}

// Least-norm weights over the nearest vertices that sum to 1 and reproduce the joint.
void regressJoint(const VertexMatrix& v, const Eigen::Vector3d& joint,
                  Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> row) {
  std::vector<int> order(v.rows());
  std::iota(order.begin(), order.end(), 0);
  const int k = std::min<int>(kRegressorVertices, int(v.rows()));
  std::partial_sort(order.begin(), order.begin() + k, order.end(), [&](int a, int b) {
    return (v.row(a).transpose() - joint).squaredNorm() <
           (v.row(b).transpose() - joint).squaredNorm();
  });
  Eigen::MatrixXd c(4, k);
  for (int i = 0; i < k; ++i) c.col(i) << v.row(order[i]).transpose(), 1.0;
  const Eigen::VectorXd w0 = Eigen::VectorXd::Constant(k, 1.0 / k);
  Eigen::Vector4d target;
  target << joint, 1.0;
  const Eigen::Vector4d residual = target - c * w0;
  const Eigen::VectorXd w = w0 + c.transpose() * (c * c.transpose()).ldlt().solve(residual);
  for (int i = 0; i < k; ++i) row[order[i]] = w[i];
}

}  // namespace

BodyModel makeProceduralBodyModel(const ProceduralBodyOptions& options) {
  const auto& bones = procedural::bones();
  const JointMatrix& J = proceduralTemplateJoints();
  BodyModel::Arrays a;
  procedural::polygonise(options.gridSpacing, a.vTemplate, a.faces);
  const Eigen::Index V = a.vTemplate.rows();
  a.parents = kParents;

  a.weights = Eigen::MatrixXd::Zero(V, kJ);
  a.shapedirs = Eigen::MatrixXd::Zero(3 * V, BodyModel::kBetas);
  const auto dirs = shapeDirections();
  std::vector<std::array<Eigen::Vector3d, 24>> deltas;
  for (const auto& d : dirs) deltas.push_back(jointDisplacements(d));
  for (Eigen::Index v = 0; v < V; ++v) {
    const Eigen::Vector3d x = a.vTemplate.row(v).transpose();
    const BoneInfluence in = influenceOf(x);
    for (std::size_t s = 0; s < bones.size(); ++s) {
      if (in.weight[s] == 0.0) continue;
      const Bone& b = bones[s];
      splitToJoints(b, in.t[s], in.weight[s], a.weights.row(v));
      const Eigen::Vector3d axisPoint = b.a + in.t[s] * (b.b - b.a);
      for (int k = 0; k < BodyModel::kBetas; ++k) {
        const Eigen::Vector3d d = deltas[k][b.owner] + in.t[s] * dirs[k].sigma[s] * (b.b - b.a) +
                                  dirs[k].gamma[s] * (x - axisPoint);
        a.shapedirs.block<3, 1>(3 * v, k) += in.weight[s] * d;
      }
    }
  }

  a.jointRegressor = Eigen::MatrixXd::Zero(kJ, V);
  for (int j = 0; j < kJ; ++j)
    regressJoint(a.vTemplate, J.row(j).transpose(), a.jointRegressor.row(j));

  // Bulge = c * blend * (1 - cos angle) * normal, and (1 - cos) = -trace(R - I) / 2.
  a.posedirs = Eigen::MatrixXd::Zero(3 * V, BodyModel::kPoseFeatures);
  if (options.correctiveBulge != 0.0) {
    const VertexMatrix normals = vertexNormals(a.vTemplate, a.faces);
    for (Eigen::Index v = 0; v < V; ++v)
      for (int j = 1; j < kJ; ++j) {
        const double blend = 2.0 * std::min(a.weights(v, j), a.weights(v, kParents[j]));
        if (blend <= 0) continue;
        for (int c = 0; c < 3; ++c)
          for (int diag : {0, 4, 8})
            a.posedirs(3 * v + c, 9 * (j - 1) + diag) =
                -0.5 * options.correctiveBulge * blend * normals(v, c);
      }
  }
  return BodyModel(std::move(a), "<procedural body>");
}

void writeProceduralBodyModel(const std::filesystem::path& path,
                              const ProceduralBodyOptions& options) {
  makeProceduralBodyModel(options).save(path);
}

}  // namespace s4d
