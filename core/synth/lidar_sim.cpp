#include "core/synth/lidar_sim.h"

#include <algorithm>
#include <cmath>

namespace s4d::synth {
namespace {
constexpr std::uint32_t kPerformerAlbedo = 0x3a5fa0;  // blue clothing

float intensityOf(std::uint32_t albedo, const Eigen::Vector3d& normal, const Eigen::Vector3d& dir,
                  double range) {
  const double lum =
      (0.299 * ((albedo >> 16) & 0xff) + 0.587 * ((albedo >> 8) & 0xff) + 0.114 * (albedo & 0xff)) /
      255.0;
  const double cosine = std::abs(normal.dot(dir));
  const double falloff = 1.0 / (1.0 + 0.01 * range);
  return static_cast<float>(std::clamp(255.0 * lum * (0.2 + 0.8 * cosine) * falloff, 0.0, 255.0));
}
}  // namespace

Eigen::Vector3d lidarRayDirection(const LidarModel& m, int beam, int column) {
  const double fov = m.verticalFovDeg * M_PI / 180.0;
  const double el = m.beams > 1 ? fov / 2 - fov * beam / (m.beams - 1) : 0.0;
  const double az = 2 * M_PI * column / m.columns;
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

LidarFrame simulateLidarFrame(const LidarModel& m, const Scene& scene, const TriangleBvh& performer,
                              const Eigen::Isometry3d& sensorToWorld, double startTime,
                              double sweepSeconds, Rng& rng) {
  LidarFrame frame;
  PointCloud& c = frame.cloud;
  const std::size_t expected = static_cast<std::size_t>(m.beams) * m.columns;
  c.xyz.reserve(expected);
  c.intensity.reserve(expected);
  c.ring.reserve(expected);
  c.time.reserve(expected);
  // Directions per beam at column 0, turned per column about the spin axis.
  const Eigen::Matrix3d R = sensorToWorld.linear();
  const Eigen::Vector3d origin = sensorToWorld.translation();
  for (int col = 0; col < m.columns; ++col) {
    const double t = startTime + sweepSeconds * col / m.columns;
    for (int beam = 0; beam < m.beams; ++beam) {
      const Eigen::Vector3d dir = R * lidarRayDirection(m, beam, col);
      const double u = rng.uniform();
      if (u < m.dropoutRate) continue;
      double range = 0;
      float intensity = 0;
      bool human = false;
      if (u < m.dropoutRate + m.strayRate) {
        range = rng.uniform(m.minRange + 0.2, std::min(m.maxRange, 30.0));  // spurious echo
        intensity = static_cast<float>(rng.uniform(0, 20));
      } else {
        const auto sceneHit = scene.intersect(origin, dir, m.minRange, m.maxRange);
        const auto bodyHit = performer.intersect(origin, dir, m.minRange,
                                                 sceneHit ? sceneHit->distance : m.maxRange);
        if (bodyHit) {
          range = bodyHit->distance;
          intensity = intensityOf(kPerformerAlbedo, bodyHit->normal, dir, range);
          human = true;
        } else if (sceneHit) {
          range = sceneHit->distance;
          intensity = intensityOf(sceneHit->color, sceneHit->normal, dir, range);
        } else {
          continue;  // sky
        }
        range += rng.normal(m.rangeNoise);
        if (range < m.minRange) continue;
      }
      if (human) frame.humanIndices.push_back(static_cast<std::uint32_t>(c.xyz.size()));
      c.xyz.push_back((origin + dir * range).cast<float>());
      c.intensity.push_back(intensity);
      c.ring.push_back(static_cast<std::uint16_t>(beam));
      c.time.push_back(t);
    }
  }
  return frame;
}

}  // namespace s4d::synth
