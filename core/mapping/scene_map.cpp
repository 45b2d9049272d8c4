#include "core/mapping/scene_map.h"

#include <chrono>
#include <cmath>
#include <string>

#include "core/base/error.h"

namespace s4d::mapping {

void SceneMapOptions::check() const {
  const auto bad = [](const char* field, const std::string& why) {
    throw InvalidArgument(std::string("scene map option ") + field + ": " + why);
  };
  if (!(voxelSize >= 0.005 && voxelSize <= 10)) bad("voxelSize", "must be in [0.005, 10] m");
  if (frameStride < 1) bad("frameStride", "must be >= 1");
  if (rayStride < 1) bad("rayStride", "must be >= 1");
  if (!(carveEndMargin >= 0 && std::isfinite(carveEndMargin)))
    bad("carveEndMargin", "must be >= 0");
  if (!(minRange >= 0 && maxRange > minRange)) bad("minRange/maxRange", "need 0 <= min < max");
  if (minHitFrames < 1) bad("minHitFrames", "must be >= 1");
  if (!(maxPassRatio >= 0 && std::isfinite(maxPassRatio))) bad("maxPassRatio", "must be >= 0");
  if (maxVoxels < 1) bad("maxVoxels", "must be >= 1");
}

SceneMapBuilder::SceneMapBuilder(const SceneMapOptions& options)
    : options_(options), inv_(1.0 / options.voxelSize), table_("scene map", options.maxVoxels) {
  options_.check();
}

std::uint64_t SceneMapBuilder::keyOf(const Eigen::Vector3d& p) const {
  return packVoxel(static_cast<std::int64_t>(std::floor(p.x() * inv_)),
                   static_cast<std::int64_t>(std::floor(p.y() * inv_)),
                   static_cast<std::int64_t>(std::floor(p.z() * inv_)));
}

bool SceneMapBuilder::inRange(const Eigen::Vector3d& sensor, const Eigen::Vector3f& p) const {
  if (!p.allFinite()) return false;
  const double r = (p.cast<double>() - sensor).norm();
  return r >= options_.minRange && r <= options_.maxRange;
}

void SceneMapBuilder::addHits(const Eigen::Vector3d& sensor, const PointCloud& world,
                              std::uint32_t frame) {
  if (!world.hasIntensity()) withIntensity_ = false;
  const std::uint32_t stamp = frame + 1;
  for (std::size_t i = 0; i < world.size(); ++i) {
    const Eigen::Vector3f& p = world.xyz[i];
    if (!inRange(sensor, p)) continue;
    const Eigen::Vector3d pd = p.cast<double>();
    const std::uint64_t key = keyOf(pd);
    if (key == kNoVoxel) continue;
    MapVoxel& v = table_.insert(key);
    const Eigen::Vector3d corner = unpackVoxel(key).cast<double>() * options_.voxelSize;
    v.sum += (pd - corner).cast<float>();
    ++v.points;
    if (withIntensity_) v.intensitySum += world.intensity[i];
    if (v.stamp != stamp) {
      v.stamp = stamp;
      ++v.hitFrames;
    }
    ++stats_.returns;
  }
  stats_.memoryBytes = std::max(stats_.memoryBytes, table_.memoryBytes());
}

void SceneMapBuilder::addPasses(const Eigen::Vector3d& sensor, const PointCloud& world,
                                std::uint32_t frame) {
  // Stamps of pass 1 are frame + 1; pass 2 uses a disjoint range so the first ray of a frame
  // through a voxel always counts.
  const std::uint32_t stamp = 0x80000000u | (frame + 1);
  const auto step = static_cast<std::size_t>(options_.rayStride);
  for (std::size_t i = 0; i < world.size(); i += step) {
    const Eigen::Vector3f& p = world.xyz[i];
    if (!inRange(sensor, p)) continue;
    const Eigen::Vector3d pd = p.cast<double>();
    const Eigen::Vector3d ray = pd - sensor;
    const double length = ray.norm();
    if (length <= options_.carveEndMargin) continue;
    const Eigen::Vector3d end = sensor + ray * ((length - options_.carveEndMargin) / length);
    ++stats_.raysCast;
    traverseVoxels(sensor, end, inv_, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      const std::uint64_t key = packVoxel(x, y, z);
      if (key == kNoVoxel) return true;
      if (MapVoxel* v = table_.find(key); v && v->stamp != stamp) {
        v->stamp = stamp;
        ++v->passFrames;
      }
      return true;
    });
  }
}

void SceneMapBuilder::finish() {
  stats_.voxels = table_.size();
  stats_.carvedVoxels = stats_.sparseVoxels = stats_.mapPoints = 0;
  table_.forEach([&](std::uint64_t, MapVoxel& v) {
    if (v.hitFrames < options_.minHitFrames) {
      v.kept = false;
      ++stats_.sparseVoxels;
    } else if (options_.carve && double(v.passFrames) > options_.maxPassRatio * v.hitFrames) {
      v.kept = false;
      ++stats_.carvedVoxels;
    } else {
      v.kept = true;
      ++stats_.mapPoints;
    }
  });
  stats_.memoryBytes = std::max(stats_.memoryBytes, table_.memoryBytes());
  stats_.bytesPerVoxel = stats_.voxels ? double(stats_.memoryBytes) / stats_.voxels : 0;
}

bool SceneMapBuilder::isStatic(const Eigen::Vector3f& p) const {
  if (!p.allFinite()) return false;
  const std::uint64_t key = keyOf(p.cast<double>());
  const MapVoxel* v = key == kNoVoxel ? nullptr : table_.find(key);
  return v && v->kept;
}

PointCloud SceneMapBuilder::cloud() const {
  PointCloud out;
  out.xyz.reserve(stats_.mapPoints);
  if (withIntensity_) out.intensity.reserve(stats_.mapPoints);
  table_.forEach([&](std::uint64_t key, const MapVoxel& v) {
    if (!v.kept) return;
    const Eigen::Vector3d corner = unpackVoxel(key).cast<double>() * options_.voxelSize;
    out.xyz.push_back((corner + (v.sum / float(v.points)).cast<double>()).cast<float>());
    if (withIntensity_) out.intensity.push_back(v.intensitySum / float(v.points));
  });
  return out;
}

SceneMapResult buildSceneMap(const MapInput& input, const SceneMapOptions& options, JobContext& job,
                             std::unique_ptr<SceneMapBuilder>* builderOut) {
  const auto start = std::chrono::steady_clock::now();
  auto builder = std::make_unique<SceneMapBuilder>(options);
  const std::size_t n = input.size();
  const auto stride = static_cast<std::size_t>(options.frameStride);
  const int passes = options.carve ? 2 : 1;
  for (int pass = 0; pass < passes; ++pass) {
    const char* stage = pass == 0 ? "mapping: accumulating hits" : "mapping: carving free space";
    for (std::size_t i = 0; i < n; i += stride) {
      job.throwIfCancelled();
      job.reportProgress((pass + double(i) / n) / passes, stage);
      const auto cloud = input.worldFrame(i);
      if (!cloud) continue;  // a gap in the capture
      const Eigen::Vector3d sensor = input.poses[i].translation;
      const auto frame = static_cast<std::uint32_t>(i);
      if (pass == 0) {
        builder->addHits(sensor, *cloud, frame);
        ++builder->stats().framesUsed;
      } else {
        builder->addPasses(sensor, *cloud, frame);
      }
    }
  }
  builder->finish();
  job.reportProgress(1.0, "mapping: done");
  SceneMapResult result;
  result.cloud = builder->cloud();
  builder->stats().seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.stats = builder->stats();
  if (builderOut) *builderOut = std::move(builder);
  return result;
}

}  // namespace s4d::mapping
