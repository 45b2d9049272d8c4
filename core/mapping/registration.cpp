#include "core/mapping/registration.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/ndt.h>

#include "core/base/error.h"
#include "core/pointcloud/pcd.h"
#include "core/pointcloud/ply.h"
#include "core/pointcloud/voxel_accumulator.h"

namespace s4d::mapping {

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud::Ptr toPcl(const PointCloud& cloud, const Eigen::Vector3d& shift) {
  Cloud::Ptr out(new Cloud);
  out->reserve(cloud.size());
  for (const auto& p : cloud.xyz) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3f q = (p.cast<double>() - shift).cast<float>();
    out->push_back(pcl::PointXYZ(q.x(), q.y(), q.z()));
  }
  return out;
}

Eigen::Matrix4d translation(const Eigen::Vector3d& t) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 1>(0, 3) = t;
  return m;
}

}  // namespace

RegistrationMethod parseRegistrationMethod(const std::string& name) {
  if (name == "gicp") return RegistrationMethod::Gicp;
  if (name == "ndt") return RegistrationMethod::Ndt;
  if (name == "icp") return RegistrationMethod::Icp;
  throw InvalidArgument("registration method '" + name + "': expected gicp, ndt or icp");
}

const char* registrationMethodName(RegistrationMethod method) {
  switch (method) {
    case RegistrationMethod::Gicp:
      return "gicp";
    case RegistrationMethod::Ndt:
      return "ndt";
    case RegistrationMethod::Icp:
      return "icp";
  }
  return "?";
}

void RegistrationOptions::check() const {
  const auto bad = [](const char* field, const char* why) {
    throw InvalidArgument(std::string("registration option ") + field + ": " + why);
  };
  if (!(voxelSize >= 0 && std::isfinite(voxelSize))) bad("voxelSize", "must be >= 0");
  if (maxIterations < 1 || maxIterations > 10000) bad("maxIterations", "must be in [1, 10000]");
  if (!(maxCorrespondenceDistance > 0)) bad("maxCorrespondenceDistance", "must be > 0");
  if (!(ndtResolution > 0)) bad("ndtResolution", "must be > 0");
  if (!(ndtStepSize > 0)) bad("ndtStepSize", "must be > 0");
  if (!(transformationEpsilon >= 0)) bad("transformationEpsilon", "must be >= 0");
  if (!(inlierDistance > 0)) bad("inlierDistance", "must be > 0");
}

PointCloud voxelDownsample(const PointCloud& cloud, double voxelSize) {
  if (voxelSize <= 0 || cloud.empty()) return cloud;
  PointCloud xyz;
  xyz.xyz = cloud.xyz;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  for (const auto& p : cloud.xyz)
    if (p.allFinite()) {
      origin = p.cast<double>();
      break;
    }
  VoxelAccumulator acc(static_cast<float>(voxelSize), origin, false, false);
  acc.add(xyz);
  return acc.centroids();
}

struct ScanRegistrar::Impl {
  RegistrationOptions options;
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  Cloud::Ptr target;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  std::unique_ptr<pcl::Registration<pcl::PointXYZ, pcl::PointXYZ>> reg;
};

ScanRegistrar::ScanRegistrar(const RegistrationOptions& options) : impl_(new Impl) {
  options.check();
  impl_->options = options;
  switch (options.method) {
    case RegistrationMethod::Gicp: {
      auto g =
          std::make_unique<pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>>();
      g->setMaxCorrespondenceDistance(options.maxCorrespondenceDistance);
      impl_->reg = std::move(g);
      break;
    }
    case RegistrationMethod::Ndt: {
      auto n = std::make_unique<pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ>>();
      n->setResolution(static_cast<float>(options.ndtResolution));
      n->setStepSize(options.ndtStepSize);
      impl_->reg = std::move(n);
      break;
    }
    case RegistrationMethod::Icp: {
      auto i = std::make_unique<pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>>();
      i->setMaxCorrespondenceDistance(options.maxCorrespondenceDistance);
      impl_->reg = std::move(i);
      break;
    }
  }
  impl_->reg->setMaximumIterations(options.maxIterations);
  impl_->reg->setTransformationEpsilon(options.transformationEpsilon);
}

ScanRegistrar::~ScanRegistrar() = default;

void ScanRegistrar::setTarget(const PointCloud& targetIn) {
  const PointCloud target = voxelDownsample(targetIn, impl_->options.voxelSize);
  if (target.size() < 10)
    throw InvalidArgument("registration target has " + std::to_string(target.size()) +
                          " points (at least 10 needed)");
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : target.xyz) c += p.cast<double>();
  impl_->shift = c / double(target.size());
  impl_->target = toPcl(target, impl_->shift);
  impl_->tree.setInputCloud(impl_->target);
  impl_->reg->setInputTarget(impl_->target);
}

RegistrationResult ScanRegistrar::align(const PointCloud& sourceIn, const Eigen::Matrix4d& guess) {
  if (!impl_->target) throw InvalidArgument("registration: no target set");
  const auto start = std::chrono::steady_clock::now();
  const PointCloud source = voxelDownsample(sourceIn, impl_->options.voxelSize);
  if (source.size() < 10)
    throw InvalidArgument("registration source has " + std::to_string(source.size()) +
                          " points (at least 10 needed)");
  // Both clouds are shifted by -c: T' = Tr(-c) T Tr(c).
  Cloud::Ptr src = toPcl(source, impl_->shift);
  const Eigen::Matrix4d shiftIn = translation(impl_->shift), shiftOut = translation(-impl_->shift);
  const Eigen::Matrix4f guessShifted = (shiftOut * guess * shiftIn).cast<float>();
  impl_->reg->setInputSource(src);
  Cloud aligned;
  impl_->reg->align(aligned, guessShifted);
  const Eigen::Matrix4d found = impl_->reg->getFinalTransformation().cast<double>();

  RegistrationResult r;
  r.transform = shiftIn * found * shiftOut;
  r.converged = impl_->reg->hasConverged();
  r.sourcePoints = src->size();
  r.targetPoints = impl_->target->size();
  std::vector<int> index(1);
  std::vector<float> sq(1);
  const double maxSq = impl_->options.inlierDistance * impl_->options.inlierDistance;
  std::size_t inliers = 0;
  double sum = 0;
  const Eigen::Matrix4f f = found.cast<float>();
  for (const auto& p : src->points) {
    const Eigen::Vector4f q = f * Eigen::Vector4f(p.x, p.y, p.z, 1.0f);
    if (impl_->tree.nearestKSearch(pcl::PointXYZ(q.x(), q.y(), q.z()), 1, index, sq) < 1) continue;
    if (sq[0] > maxSq) continue;
    ++inliers;
    sum += sq[0];
  }
  r.fitness = src->empty() ? 0 : double(inliers) / double(src->size());
  r.inlierRmse = inliers ? std::sqrt(sum / double(inliers)) : 0;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

RegistrationResult registerClouds(const PointCloud& source, const PointCloud& target,
                                  const RegistrationOptions& options,
                                  const Eigen::Matrix4d& guess) {
  ScanRegistrar registrar(options);
  registrar.setTarget(target);
  return registrar.align(source, guess);
}

PointCloud readCloudFile(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".pcd") return readPcd(path).cloud;
  if (ext == ".ply") return readPlyCloud(path);
  throw FormatError(path.string(), "not a point cloud file (expected .pcd or .ply)");
}

}  // namespace s4d::mapping
