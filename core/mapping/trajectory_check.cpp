#include "core/mapping/trajectory_check.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/base/error.h"
#include "core/pointcloud/voxel_accumulator.h"

namespace s4d::mapping {

void TrajectoryCheckOptions::check() const {
  const auto bad = [](const char* field, const char* why) {
    throw InvalidArgument(std::string("trajectory check option ") + field + ": " + why);
  };
  if (!(translationThreshold > 0)) bad("translationThreshold", "must be > 0");
  if (!(rotationThresholdDeg > 0)) bad("rotationThresholdDeg", "must be > 0");
  if (stride < 1) bad("stride", "must be >= 1");
  if (!(scanVoxel > 0)) bad("scanVoxel", "must be > 0");
  if (!(mapVoxel > 0)) bad("mapVoxel", "must be > 0");
  if (!(localMapRadius > 0)) bad("localMapRadius", "must be > 0");
  if (targetRefreshFrames < 1) bad("targetRefreshFrames", "must be >= 1");
  if (!(minFitness >= 0 && minFitness <= 1)) bad("minFitness", "must be in [0, 1]");
  registration.check();
}

std::size_t TrajectoryCheckResult::flaggedCount() const {
  std::size_t n = 0;
  for (const auto& f : frames) n += f.flagged;
  return n;
}

namespace {

// Points of the map within `radius` of `centre`.
PointCloud localMap(const VoxelAccumulator& map, const Eigen::Vector3d& centre, double radius) {
  PointCloud all = map.centroids();
  PointCloud out;
  const float r2 = static_cast<float>(radius * radius);
  const Eigen::Vector3f c = centre.cast<float>();
  for (const auto& p : all.xyz)
    if ((p - c).squaredNorm() <= r2) out.xyz.push_back(p);
  return out;
}

PointCloud transformed(const PointCloud& cloud, const Eigen::Isometry3d& t) {
  PointCloud out;
  out.xyz.reserve(cloud.size());
  const Eigen::Isometry3f tf = t.cast<float>();
  for (const auto& p : cloud.xyz) out.xyz.push_back(tf * p);
  return out;
}

}  // namespace

TrajectoryCheckResult checkTrajectory(const MapInput& input, const TrajectoryCheckOptions& options,
                                      JobContext& job) {
  options.check();
  const auto start = std::chrono::steady_clock::now();
  TrajectoryCheckResult result;
  if (input.size() == 0) return result;
  const Eigen::Vector3d origin = input.poses.front().translation;
  VoxelAccumulator map(static_cast<float>(options.mapVoxel), origin, false, false);
  ScanRegistrar registrar(options.registration);
  int sinceRefresh = options.targetRefreshFrames;  // build the target at the first check
  const std::size_t n =
      options.endFrame > 0 ? std::min(options.endFrame, input.size()) : input.size();
  for (std::size_t i = options.beginFrame; i < n; i += static_cast<std::size_t>(options.stride)) {
    job.throwIfCancelled();
    job.reportProgress(double(i) / double(n), "checking trajectory");
    const auto worldFrame = input.worldFrame(i);
    if (!worldFrame) continue;  // a gap in the capture: nothing to register
    FrameCheck fc;
    fc.frame = i;
    fc.frameId = input.poses[i].frameId;
    fc.time = input.poses[i].time;
    fc.given = input.sensorToWorld(i);
    // The scan in the sensor frame: the world points moved back by the given pose.
    const PointCloud world = voxelDownsample(*worldFrame, options.scanVoxel);
    const PointCloud scan = transformed(world, fc.given.inverse());
    fc.registered = fc.given;
    if (!result.frames.empty() && scan.size() >= 10) {
      if (sinceRefresh >= options.targetRefreshFrames) {
        const PointCloud target = localMap(map, fc.given.translation(), options.localMapRadius);
        if (target.size() >= 10) {
          registrar.setTarget(target);
          sinceRefresh = 0;
        }
      }
      ++sinceRefresh;
      const RegistrationResult r = registrar.align(scan, fc.given.matrix());
      fc.converged = r.converged;
      fc.fitness = r.fitness;
      fc.registered.matrix() = r.transform;
      fc.registered.linear() =
          Eigen::Quaterniond(r.transform.block<3, 3>(0, 0)).normalized().toRotationMatrix();
      const Eigen::Isometry3d delta = fc.given.inverse() * fc.registered;
      fc.translationError = (fc.registered.translation() - fc.given.translation()).norm();
      fc.rotationErrorDeg = Eigen::AngleAxisd(delta.linear()).angle() * 180.0 / M_PI;
      char text[160];
      if (!r.converged || r.fitness < options.minFitness) {
        fc.flagged = true;
        std::snprintf(text, sizeof text, "scan-to-map registration failed (fitness %.2f)",
                      r.fitness);
        fc.problem = text;
      } else if (fc.translationError > options.translationThreshold ||
                 fc.rotationErrorDeg > options.rotationThresholdDeg) {
        fc.flagged = true;
        std::snprintf(text, sizeof text,
                      "trajectory disagrees with scan-to-map registration by %.3f m, %.2f deg",
                      fc.translationError, fc.rotationErrorDeg);
        fc.problem = text;
      }
      // A failed registration leaves the frame out of the map; otherwise the registered pose
      // places it.
      if (fc.converged && fc.fitness >= options.minFitness)
        map.add(transformed(scan, fc.registered));
    } else {
      fc.converged = true;
      fc.fitness = 1;
      map.add(world);  // the first frame seeds the map at its given pose
    }
    result.frames.push_back(std::move(fc));
  }
  job.reportProgress(1.0, "checking trajectory: done");
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace s4d::mapping
