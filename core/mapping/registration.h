#pragma once
// Rigid registration of two point clouds (PCL's GICP, NDT or point-to-point ICP behind a
// plain interface). Both clouds are voxel-downsampled first; coordinates are re-centred on
// the target's centroid so the float arithmetic inside PCL stays precise far from the origin.

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "core/model/point_cloud.h"

namespace s4d::mapping {

enum class RegistrationMethod { Gicp, Ndt, Icp };
// "gicp" | "ndt" | "icp"; throws InvalidArgument otherwise.
RegistrationMethod parseRegistrationMethod(const std::string& name);
const char* registrationMethodName(RegistrationMethod method);

struct RegistrationOptions {
  RegistrationMethod method = RegistrationMethod::Gicp;
  double voxelSize = 0.25;  // downsampling of both clouds; 0 = none
  int maxIterations = 64;
  double maxCorrespondenceDistance = 1.0;  // metres (GICP, ICP)
  double ndtResolution = 1.0;              // metres: NDT cell size
  double ndtStepSize = 0.1;                // metres: NDT line search step
  double transformationEpsilon = 1e-8;     // convergence on the change of the transform
  // Fitness = fraction of the (downsampled) source points with a target point nearer than
  // this after alignment; inlier RMSE is over those pairs.
  double inlierDistance = 0.5;
  // Throws InvalidArgument naming the first bad field.
  void check() const;
};

struct RegistrationResult {
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();  // source -> target frame
  bool converged = false;
  double fitness = 0;     // in [0, 1], see RegistrationOptions::inlierDistance
  double inlierRmse = 0;  // metres
  std::size_t sourcePoints = 0, targetPoints = 0;  // after downsampling
  double seconds = 0;
};

// One point per occupied voxel (the centroid); the cloud itself when voxelSize <= 0.
PointCloud voxelDownsample(const PointCloud& cloud, double voxelSize);

// Registers many sources against one target (the target's search structures are built once).
class ScanRegistrar {
 public:
  explicit ScanRegistrar(const RegistrationOptions& options);
  ~ScanRegistrar();
  ScanRegistrar(const ScanRegistrar&) = delete;
  ScanRegistrar& operator=(const ScanRegistrar&) = delete;

  // Downsamples and indexes the target. Throws InvalidArgument when it has < 10 points.
  void setTarget(const PointCloud& target);
  // Aligns the source, starting from `guess` (source -> target).
  RegistrationResult align(const PointCloud& source,
                           const Eigen::Matrix4d& guess = Eigen::Matrix4d::Identity());

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

RegistrationResult registerClouds(const PointCloud& source, const PointCloud& target,
                                  const RegistrationOptions& options,
                                  const Eigen::Matrix4d& guess = Eigen::Matrix4d::Identity());

// A cloud file by its extension: .pcd or .ply (vertices). Throws FormatError otherwise.
PointCloud readCloudFile(const std::filesystem::path& path);

}  // namespace s4d::mapping
