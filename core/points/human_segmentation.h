#pragma once
// The performer's points in one LiDAR frame (world coordinates, Z up): crop a cylinder around
// the predicted body position, remove the ground (RANSAC plane near the feet), cluster the
// rest (Euclidean clustering) and keep the cluster that matches a body, then check that it is
// plausible. PCL stays inside the .cpp file.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/model/point_cloud.h"

namespace s4d::points {

struct HumanSegmentationOptions {
  // Crop: points within cropRadius (metres, horizontal) of the predicted position and between
  // cropBelow under and cropAbove over it. The prediction is about the pelvis.
  double cropRadius = 1.2;
  double cropBelow = 1.6;
  double cropAbove = 1.4;
  // Ground: up to maxGroundPlanes near-horizontal RANSAC planes among the points below the
  // prediction (the ground; on stairs the step tops), each with at least groundMinInliers
  // inliers in one connected patch wider than minGroundExtent (wider than a body part) and
  // with depth (standard deviation across its long side >= minGroundDepthStd: a ring on a wall
  // is a line). Points within groundClearance of a plane are ground; the clearance covers half
  // a stair riser.
  double groundDistance = 0.05;
  double groundClearance = 0.08;
  double groundMaxTiltDeg = 25.0;
  int groundMinInliers = 30;
  int maxGroundPlanes = 4;
  double minGroundExtent = 1.0;
  double minGroundDepthStd = 0.05;
  // Euclidean clustering: neighbours closer than the tolerance join a cluster. The tolerance
  // grows with the range from the sensor (sparser rings far away) when the sensor is known.
  double clusterTolerance = 0.12;           // metres, at any range
  double clusterTolerancePerMetre = 0.035;  // metres of tolerance per metre of range
  double maxClusterTolerance = 0.5;
  int minClusterSize = 3;
  int maxClusterSize = 200'000;
  // Clusters (pieces of a limb cut off by occlusion) whose points come within attachDistance of
  // the chosen cluster's box join it, when the result still has a plausible extent.
  double attachDistance = 0.25;
  // The chosen cluster's centroid must be within this horizontal distance of the prediction.
  double maxCentroidOffset = 0.9;
  // Validity of the result.
  int minPoints = 10;
  double minHeight = 0.3;  // metres, vertical extent of the points
  double maxHeight = 2.3;
  double maxHorizontalExtent = 1.6;  // metres, largest horizontal side of the box
  void check() const;                // throws InvalidArgument naming the field
};

struct HumanSegment {
  std::vector<std::uint32_t> indices;  // into the frame's points, ascending
  std::vector<Eigen::Vector3f> added;  // points an annotator added (not in the frame)
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  bool valid = false;
  std::string reason;  // why the segment is invalid (empty when valid)
  // Diagnostics.
  std::size_t croppedPoints = 0;
  std::size_t groundPoints = 0;
  std::size_t clusters = 0;
  std::size_t groundPlanes = 0;
  std::optional<double> groundHeight;  // main plane's height under the prediction, when found
};

// Segments the performer near predictedPosition (about the pelvis). `sensorPosition`, when
// given, scales the cluster tolerance with range. Non-finite points are ignored. Throws
// InvalidArgument for bad options or a non-finite prediction.
HumanSegment segmentHuman(const PointCloud& frame, const Eigen::Vector3d& predictedPosition,
                          const HumanSegmentationOptions& options = {},
                          const std::optional<Eigen::Vector3d>& sensorPosition = std::nullopt);

// Centroid and validity of the segment's points (indices into `frame` plus `added`) by the
// options' rules; used after edits too. Indices out of range are an InvalidArgument.
void evaluateHumanSegment(const PointCloud& frame, const HumanSegmentationOptions& options,
                          HumanSegment& segment);

}  // namespace s4d::points
