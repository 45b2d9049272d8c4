#pragma once
// A point cloud as structure of arrays: xyz always, the other channels when the source has
// them (empty otherwise, or of the same length as xyz).

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace s4d {

struct PointCloud {
  std::vector<Eigen::Vector3f> xyz;
  std::vector<float> intensity;   // optional
  std::vector<std::uint16_t> ring;  // optional: laser beam index
  std::vector<double> time;       // optional: per-point timestamp (seconds)
  std::vector<std::uint32_t> rgb;  // optional: packed 0x00RRGGBB

  std::size_t size() const { return xyz.size(); }
  bool empty() const { return xyz.empty(); }
  bool hasIntensity() const { return !intensity.empty(); }
  bool hasRing() const { return !ring.empty(); }
  bool hasTime() const { return !time.empty(); }
  bool hasRgb() const { return !rgb.empty(); }
  std::size_t memoryBytes() const {
    return xyz.size() * sizeof(Eigen::Vector3f) + intensity.size() * sizeof(float) +
           ring.size() * sizeof(std::uint16_t) + time.size() * sizeof(double) +
           rgb.size() * sizeof(std::uint32_t);
  }
};

}  // namespace s4d
