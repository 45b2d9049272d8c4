#pragma once
// Least-squares similarity between two point sets (Umeyama 1991, "Least-squares estimation
// of transformation parameters between two point patterns"): finds R, t, c minimizing
//   sum_i || target_i - (c R source_i + t) ||^2
// with R a proper rotation (the reflection case is fixed by flipping the smallest singular
// direction, eq. 43). Used for trajectory alignment (evo: x = estimate, y = reference) and
// for per-frame Procrustes alignment of joints (PA-MPJPE).

#include <Eigen/Core>

namespace s4d::eval {

// p' = scale * rotation * p + translation.
struct Similarity3 {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const {
    return scale * (rotation * p) + translation;
  }
};

// Points as N rows of (x, y, z): joints, vertices, trajectory positions.
using PointRows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

// withScale = false: rigid (scale 1). Throws InvalidArgument when the sets differ in size,
// are empty, or their cross-covariance has rank < 2 (all points on one line or one point:
// the rotation is not determined), as evo refuses them.
Similarity3 umeyamaAlignment(const Eigen::Ref<const PointRows>& source,
                             const Eigen::Ref<const PointRows>& target, bool withScale);

}  // namespace s4d::eval
