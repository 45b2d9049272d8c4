#include "core/points/ground_plane.h"

#include <cmath>
#include <string>

#include <pcl/ModelCoefficients.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <Eigen/Eigenvalues>

#include "core/base/error.h"

namespace s4d::points {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// Least-squares plane through the given points (smallest principal axis), normal up.
void refitPlane(const PointCloud& cloud, const std::vector<std::uint32_t>& idx,
                Eigen::Vector3d& normal, double& offset) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto i : idx) mean += cloud.xyz[i].cast<double>();
  mean /= static_cast<double>(idx.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto i : idx) {
    const Eigen::Vector3d d = cloud.xyz[i].cast<double>() - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d n = eig.eigenvectors().col(0);  // smallest eigenvalue first
  if (n.z() < 0) n = -n;
  normal = n.normalized();
  offset = -normal.dot(mean);
}

}  // namespace

void GroundPlaneOptions::check() const {
  if (!(distanceThreshold > 0))
    throw InvalidArgument("ground plane: distanceThreshold must be > 0");
  if (maxIterations < 1) throw InvalidArgument("ground plane: maxIterations must be >= 1");
  if (!(probability > 0 && probability < 1))
    throw InvalidArgument("ground plane: probability must be in (0, 1)");
  if (center && (!center->allFinite() || !(radius > 0)))
    throw InvalidArgument("ground plane: the center must be finite and the radius > 0");
  if (!(maxTiltDeg > 0 && maxTiltDeg <= 90))
    throw InvalidArgument("ground plane: maxTiltDeg must be in (0, 90]");
  if (maxRansacPoints < 3) throw InvalidArgument("ground plane: maxRansacPoints must be >= 3");
}

Eigen::Matrix3d rotationToZUp(const Eigen::Vector3d& normal) {
  return Eigen::Quaterniond::FromTwoVectors(normal.normalized(), Eigen::Vector3d::UnitZ())
      .toRotationMatrix();
}

Eigen::Isometry3d GroundPlane::levelingTransform() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation;
  t.translation() = Eigen::Vector3d(0, 0, -height);
  return t;
}

GroundPlane fitGroundPlane(const PointCloud& cloud, const GroundPlaneOptions& options,
                           JobContext& job) {
  options.check();
  // The points that take part: finite, and near the center when one is given.
  std::vector<std::uint32_t> region;
  region.reserve(options.center ? 0 : cloud.size());
  const double r2 = options.radius * options.radius;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.xyz[i];
    if (!p.allFinite()) continue;
    if (options.center) {
      const double dx = p.x() - options.center->x(), dy = p.y() - options.center->y();
      if (dx * dx + dy * dy > r2) continue;
    }
    region.push_back(static_cast<std::uint32_t>(i));
  }
  if (region.size() < 3)
    throw InvalidArgument("ground plane: only " + std::to_string(region.size()) + " usable points" +
                          (options.center ? " near the picked point" : ""));
  job.throwIfCancelled();
  job.reportProgress(0.1, "fitting the ground plane");

  const std::size_t stride =
      (region.size() + options.maxRansacPoints - 1) / options.maxRansacPoints;
  pcl::PointCloud<pcl::PointXYZ>::Ptr sample(new pcl::PointCloud<pcl::PointXYZ>);
  sample->reserve(region.size() / stride + 1);
  for (std::size_t k = 0; k < region.size(); k += stride) {
    const Eigen::Vector3f& p = cloud.xyz[region[k]];
    sample->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  if (options.maxTiltDeg < 90) {
    // Only planes whose normal is within maxTiltDeg of Z: walls never win.
    seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
    seg.setAxis(Eigen::Vector3f::UnitZ());
    seg.setEpsAngle(options.maxTiltDeg * kDegToRad);
  } else {
    seg.setModelType(pcl::SACMODEL_PLANE);
  }
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(options.distanceThreshold);
  seg.setMaxIterations(options.maxIterations);
  seg.setProbability(options.probability);
  seg.setInputCloud(sample);
  pcl::PointIndices sacInliers;
  pcl::ModelCoefficients coeffs;
  seg.segment(sacInliers, coeffs);
  job.throwIfCancelled();
  if (sacInliers.indices.size() < 3 || coeffs.values.size() != 4)
    throw Error("ground plane: RANSAC found no plane within " + std::to_string(options.maxTiltDeg) +
                " degrees of horizontal");

  GroundPlane plane;
  plane.normal = Eigen::Vector3d(coeffs.values[0], coeffs.values[1], coeffs.values[2]);
  const double len = plane.normal.norm();
  if (!(len > 0) || !std::isfinite(len)) throw Error("ground plane: degenerate plane model");
  plane.normal /= len;
  plane.offset = coeffs.values[3] / len;
  if (plane.normal.z() < 0) plane.normal = -plane.normal, plane.offset = -plane.offset;
  job.reportProgress(0.6, "collecting ground points");

  // Inliers over every point of the region, a least-squares refit, and the inliers again.
  for (int round = 0; round < 2; ++round) {
    plane.inliers.clear();
    for (const auto i : region)
      if (std::abs(plane.signedDistance(cloud.xyz[i].cast<double>())) <= options.distanceThreshold)
        plane.inliers.push_back(i);
    if (plane.inliers.size() < 3) throw Error("ground plane: fewer than 3 inliers");
    if (round == 0) refitPlane(cloud, plane.inliers, plane.normal, plane.offset);
  }
  double sum = 0;
  for (const auto i : plane.inliers) {
    const double d = plane.signedDistance(cloud.xyz[i].cast<double>());
    sum += d * d;
  }
  plane.inlierRms = std::sqrt(sum / static_cast<double>(plane.inliers.size()));
  plane.tiltDeg = std::acos(std::min(1.0, plane.normal.z())) / kDegToRad;
  plane.rotation = rotationToZUp(plane.normal);
  plane.height = -plane.offset;  // (R p).z = normal . p on the plane
  job.reportProgress(1.0, "ground plane");
  return plane;
}

}  // namespace s4d::points
