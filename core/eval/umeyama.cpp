#include "core/eval/umeyama.h"

#include <limits>
#include <string>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "core/base/error.h"

namespace s4d::eval {

Similarity3 umeyamaAlignment(const Eigen::Ref<const PointRows>& source,
                             const Eigen::Ref<const PointRows>& target, bool withScale) {
  if (source.rows() != target.rows())
    throw InvalidArgument("Umeyama alignment: " + std::to_string(source.rows()) +
                          " source points but " + std::to_string(target.rows()) + " target points");
  if (source.rows() == 0) throw InvalidArgument("Umeyama alignment: no points");
  const double n = static_cast<double>(source.rows());
  const Eigen::RowVector3d meanSource = source.colwise().mean();
  const Eigen::RowVector3d meanTarget = target.colwise().mean();
  const PointRows centeredSource = source.rowwise() - meanSource;
  const PointRows centeredTarget = target.rowwise() - meanTarget;
  const double sourceVariance = centeredSource.squaredNorm() / n;
  // Sigma_xy = 1/n sum (y_i - mu_y)(x_i - mu_x)^T
  const Eigen::Matrix3d covariance = centeredTarget.transpose() * centeredSource / n;

  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d d = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < 3; ++i)
    if (d[i] > std::numeric_limits<double>::epsilon()) ++rank;
  if (rank < 2)
    throw InvalidArgument(
        "Umeyama alignment: degenerate covariance rank (points collinear or identical)");

  Eigen::Vector3d s(1, 1, 1);
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) s[2] = -1;  // reflection

  Similarity3 out;
  out.rotation = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
  out.scale = withScale ? d.dot(s) / sourceVariance : 1.0;
  out.translation = meanTarget.transpose() - out.scale * (out.rotation * meanSource.transpose());
  return out;
}

}  // namespace s4d::eval
