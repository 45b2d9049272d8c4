#pragma once
// The ground plane of a scene map or a LiDAR frame: RANSAC plane fit (PCL) over the points,
// optionally only those near a picked point, then the rotation R_WL that turns the plane's
// normal onto the world Z axis and the height of the plane, so the world becomes Z-up with
// the ground at z = 0. PCL stays inside the .cpp file.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/base/job.h"
#include "core/model/point_cloud.h"

namespace s4d::points {

struct GroundPlaneOptions {
  double distanceThreshold = 0.05;  // metres: RANSAC inlier band around the plane
  int maxIterations = 1000;
  double probability = 0.99;
  // Only points within `radius` (metres, horizontal distance) of `center` take part; unset =
  // the whole cloud. A click on the ground in the viewport gives the center.
  std::optional<Eigen::Vector3d> center;
  double radius = 10.0;
  // Planes steeper than this (normal vs. the cloud's current Z axis) are not ground: walls
  // can be bigger than the floor. Set to 90 to accept any plane.
  double maxTiltDeg = 30.0;
  // Large maps are thinned to about this many points (uniform stride) before RANSAC; the
  // inliers are then collected over every point.
  std::size_t maxRansacPoints = 50'000;
  void check() const;  // throws InvalidArgument
};

struct GroundPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, pointing up (normal.z > 0)
  double offset = 0;                                  // plane: normal . p + offset = 0
  std::vector<std::uint32_t> inliers;                 // indices into the input cloud
  // R_WL: rotation taking the cloud's frame to a world where the plane normal is +Z (the
  // smallest such rotation, no spin about Z). After it the plane is z = height.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double height = 0;
  double tiltDeg = 0;    // angle between the normal and the input Z axis
  double inlierRms = 0;  // metres, point-to-plane over the inliers

  // Distance of p above the plane (positive on the normal's side).
  double signedDistance(const Eigen::Vector3d& p) const { return normal.dot(p) + offset; }
  // The rigid transform that levels the cloud and puts the ground at z = 0.
  Eigen::Isometry3d levelingTransform() const;
};

// Throws InvalidArgument for bad options or when fewer than 3 points take part, and
// s4d::Error when no acceptable plane is found (all candidates too steep, too few inliers).
GroundPlane fitGroundPlane(const PointCloud& cloud, const GroundPlaneOptions& options,
                           JobContext& job);

// R_WL for a given up-pointing normal (smallest rotation onto +Z).
Eigen::Matrix3d rotationToZUp(const Eigen::Vector3d& normal);

}  // namespace s4d::points
