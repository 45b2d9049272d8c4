#include "core/calib/imu_alignment.h"

#include <cmath>
#include <string>

#include <Eigen/SVD>

#include "core/base/error.h"

namespace s4d::calib {

void ImuAlignmentOptions::check() const {
  if (minSamples < 2) throw InvalidArgument("IMU alignment: minSamples must be at least 2");
  if (!(minSpread >= 0)) throw InvalidArgument("IMU alignment: minSpread must be >= 0");
}

ImuAlignment alignImuToWorld(const std::vector<Eigen::Vector3d>& imu,
                             const std::vector<Eigen::Vector3d>& lidar,
                             const ImuAlignmentOptions& options) {
  options.check();
  if (imu.size() != lidar.size())
    throw InvalidArgument("IMU alignment: " + std::to_string(imu.size()) + " IMU samples but " +
                          std::to_string(lidar.size()) + " LiDAR samples");
  if (imu.size() < static_cast<std::size_t>(options.minSamples))
    throw InvalidArgument("IMU alignment needs at least " + std::to_string(options.minSamples) +
                          " samples, got " + std::to_string(imu.size()));
  const double n = static_cast<double>(imu.size());
  Eigen::Vector3d meanI = Eigen::Vector3d::Zero(), meanL = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < imu.size(); ++i) {
    if (!imu[i].allFinite() || !lidar[i].allFinite())
      throw InvalidArgument("IMU alignment: sample " + std::to_string(i) + " holds NaN");
    meanI += imu[i];
    meanL += lidar[i];
  }
  meanI /= n;
  meanL /= n;
  // Cross-covariance of the centred XY positions: sum of lidar_c * imu_c^T.
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  double spreadI = 0, spreadL = 0;
  for (std::size_t i = 0; i < imu.size(); ++i) {
    const Eigen::Vector2d a = (imu[i] - meanI).head<2>();
    const Eigen::Vector2d b = (lidar[i] - meanL).head<2>();
    cov += b * a.transpose();
    spreadI += a.squaredNorm();
    spreadL += b.squaredNorm();
  }
  spreadI = std::sqrt(spreadI / n);
  spreadL = std::sqrt(spreadL / n);
  if (spreadI < options.minSpread || spreadL < options.minSpread)
    throw InvalidArgument("IMU alignment: the performer moves too little in XY (spread " +
                          std::to_string(std::min(spreadI, spreadL)) + " m, need " +
                          std::to_string(options.minSpread) + " m) to observe the heading");
  Eigen::JacobiSVD<Eigen::Matrix2d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d d = Eigen::Matrix2d::Identity();
  // A reflection is not a rotation: flip the weakest direction (Umeyama's correction).
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(1, 1) = -1;
  const Eigen::Matrix2d r2 = svd.matrixU() * d * svd.matrixV().transpose();

  ImuAlignment out;
  out.yawRad = std::atan2(r2(1, 0), r2(0, 0));
  out.rotation = Eigen::AngleAxisd(out.yawRad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.translation = meanL - out.rotation * meanI;
  double sum = 0;
  for (std::size_t i = 0; i < imu.size(); ++i)
    sum += (out.apply(imu[i]) - lidar[i]).head<2>().squaredNorm();
  out.rmsErrorXY = std::sqrt(sum / n);
  return out;
}

}  // namespace s4d::calib
