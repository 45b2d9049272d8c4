#pragma once
// A spinning multi-beam LiDAR ray cast against the scene and the performer's mesh.
// Points come out in WORLD coordinates (as SLOPER4D's lidar_frames_rot), with intensity,
// ring (beam index) and per-point time, plus which of them hit the performer.

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "core/model/point_cloud.h"
#include "core/synth/random.h"
#include "core/synth/scene.h"
#include "core/synth/triangle_bvh.h"

namespace s4d::synth {

struct LidarModel {
  int beams = 128;
  int columns = 1024;
  double verticalFovDeg = 45.0;  // beams spread evenly over +-fov/2 about the spin plane
  double maxRange = 100.0;
  double minRange = 0.3;  // returns closer than this are dropped (the helmet itself)
  double rangeNoise = 0.01;
  double dropoutRate = 0.02;
  double strayRate = 0.0005;
};

struct LidarFrame {
  PointCloud cloud;                         // world coordinates
  std::vector<std::uint32_t> humanIndices;  // points that hit the performer (ascending)
};

// One sweep: the sensor pose (sensor -> world; sensor x forward, z = spin axis) is held over
// the sweep; point times run from startTime over sweepSeconds by column.
LidarFrame simulateLidarFrame(const LidarModel& model, const Scene& scene,
                              const TriangleBvh& performer, const Eigen::Isometry3d& sensorToWorld,
                              double startTime, double sweepSeconds, Rng& rng);

// Unit direction of (beam, column) in the sensor frame.
Eigen::Vector3d lidarRayDirection(const LidarModel& model, int beam, int column);

}  // namespace s4d::synth
