#include "core/points/human_segmentation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <unordered_map>

#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include "core/base/error.h"
#include "core/points/ground_plane.h"

namespace s4d::points {
namespace {

struct Box {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  void add(const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void add(const Box& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  double height() const { return hi.z() - lo.z(); }
  double horizontalExtent() const { return std::max(hi.x() - lo.x(), hi.y() - lo.y()); }
  // Largest per-axis gap between two boxes (0 when they overlap): a cheap distance bound.
  double gap(const Box& b) const {
    return (lo - b.hi).cwiseMax(b.lo - hi).cwiseMax(0.0).maxCoeff();
  }
};

struct Cluster {
  std::vector<std::uint32_t> indices;  // into the frame
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Box box;
};

double horizontalDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::hypot(a.x() - b.x(), a.y() - b.y());
}

// The reason a point set of this size and box cannot be the performer, or empty.
std::string implausibility(std::size_t points, const Box& box, const HumanSegmentationOptions& o) {
  if (points < static_cast<std::size_t>(o.minPoints))
    return "only " + std::to_string(points) + " points (at least " + std::to_string(o.minPoints) +
           " needed)";
  if (box.height() < o.minHeight)
    return "height " + std::to_string(box.height()) + " m below " + std::to_string(o.minHeight);
  if (box.height() > o.maxHeight)
    return "height " + std::to_string(box.height()) + " m above " + std::to_string(o.maxHeight);
  if (box.horizontalExtent() > o.maxHorizontalExtent)
    return "horizontal extent " + std::to_string(box.horizontalExtent()) + " m above " +
           std::to_string(o.maxHorizontalExtent);
  return {};
}

// True when the inliers form a floor-like patch: their largest connected piece (8-connected
// cells of the tolerance's size) is wider than a body part and has depth (a ring of points on
// a wall is a line; with a slice of the body at the same height it is still two pieces).
bool isGroundPatch(const PointCloud& frame, const std::vector<std::uint32_t>& inliers,
                   double tolerance, const HumanSegmentationOptions& o) {
  // Cells keyed by their integer coordinates; a grid flood fill is linear in the points.
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells;
  auto key = [](std::int64_t cx, std::int64_t cy) {
    return (static_cast<std::uint64_t>(cx + (1 << 30)) << 32) |
           static_cast<std::uint64_t>(cy + (1 << 30));
  };
  for (const auto i : inliers) {
    const Eigen::Vector3f& p = frame.xyz[i];
    cells[key(std::llround(std::floor(p.x() / tolerance)),
              std::llround(std::floor(p.y() / tolerance)))]
        .push_back(i);
  }
  std::unordered_map<std::uint64_t, bool> seen;
  std::vector<std::uint32_t> best, piece;
  std::vector<std::uint64_t> stack;
  for (const auto& [start, unused] : cells) {
    if (seen[start]) continue;
    piece.clear();
    stack.assign(1, start);
    seen[start] = true;
    while (!stack.empty()) {
      const std::uint64_t k = stack.back();
      stack.pop_back();
      const auto& pts = cells[k];
      piece.insert(piece.end(), pts.begin(), pts.end());
      const std::int64_t cx = static_cast<std::int64_t>(k >> 32) - (1 << 30);
      const std::int64_t cy = static_cast<std::int64_t>(k & 0xffffffffu) - (1 << 30);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy) {
          const std::uint64_t n = key(cx + dx, cy + dy);
          if (cells.count(n) && !seen[n]) seen[n] = true, stack.push_back(n);
        }
    }
    if (piece.size() > best.size()) best.swap(piece);
  }
  if (best.size() < static_cast<std::size_t>(o.groundMinInliers)) return false;
  Box box;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto i : best) {
    box.add(frame.xyz[i].cast<double>());
    mean += frame.xyz[i].head<2>().cast<double>();
  }
  if (box.horizontalExtent() < o.minGroundExtent) return false;
  mean /= static_cast<double>(best.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto i : best) {
    const Eigen::Vector2d d = frame.xyz[i].head<2>().cast<double>() - mean;
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(best.size());
  const double minor =
      0.5 *
      (cov.trace() - std::sqrt(std::pow(cov(0, 0) - cov(1, 1), 2) + 4 * cov(0, 1) * cov(0, 1)));
  return std::sqrt(std::max(0.0, minor)) >= o.minGroundDepthStd;
}

// Horizontal planes among the lower half of the given points, largest first: the ground under
// the body and, on stairs, the step tops. A plane must be wider than a body (minGroundExtent)
// so that a thigh or a foot is never taken for ground.
std::vector<GroundPlane> groundPlanesUnderBody(const PointCloud& frame,
                                               std::vector<std::uint32_t> candidates,
                                               const Eigen::Vector3d& predicted, double tolerance,
                                               const HumanSegmentationOptions& o) {
  std::vector<GroundPlane> planes;
  std::erase_if(candidates, [&](std::uint32_t i) { return frame.xyz[i].z() >= predicted.z(); });
  GroundPlaneOptions g;
  g.distanceThreshold = o.groundDistance;
  g.maxTiltDeg = o.groundMaxTiltDeg;
  g.maxIterations = 200;     // a small region: a horizontal plane is found in a few draws
  g.maxRansacPoints = 4000;  // dense frames: RANSAC on a thinned sample, inliers over all
  NullJobContext job;
  PointCloud low;
  for (int round = 0; round < o.maxGroundPlanes; ++round) {
    if (candidates.size() < static_cast<std::size_t>(o.groundMinInliers)) break;
    low.xyz.clear();
    for (const auto i : candidates) low.xyz.push_back(frame.xyz[i]);
    GroundPlane plane;
    try {
      plane = fitGroundPlane(low, g, job);
    } catch (const Cancelled&) {
      throw;
    } catch (const Error&) {
      break;  // no further horizontal plane
    }
    if (plane.inliers.size() < static_cast<std::size_t>(o.groundMinInliers)) break;
    std::vector<std::uint32_t> inFrame;
    inFrame.reserve(plane.inliers.size());
    for (const auto k : plane.inliers) inFrame.push_back(candidates[k]);
    if (!isGroundPatch(frame, inFrame, tolerance, o)) break;
    std::vector<bool> inlier(candidates.size(), false);
    for (const auto k : plane.inliers) inlier[k] = true;
    std::vector<std::uint32_t> rest;
    for (std::size_t k = 0; k < candidates.size(); ++k)
      if (!inlier[k]) rest.push_back(candidates[k]);
    candidates.swap(rest);
    plane.inliers.clear();  // indices of `low`, not of the frame
    planes.push_back(std::move(plane));
  }
  return planes;
}

std::vector<Cluster> clusterPoints(const PointCloud& frame, const std::vector<std::uint32_t>& ids,
                                   double tolerance, const HumanSegmentationOptions& o) {
  std::vector<Cluster> out;
  if (ids.size() < static_cast<std::size_t>(o.minClusterSize)) return out;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(ids.size());
  for (const auto i : ids) {
    const Eigen::Vector3f& p = frame.xyz[i];
    cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(o.minClusterSize);
  ec.setMaxClusterSize(o.maxClusterSize);
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  std::vector<pcl::PointIndices> found;
  ec.extract(found);
  out.reserve(found.size());
  for (const auto& f : found) {
    Cluster c;
    c.indices.reserve(f.indices.size());
    for (const int k : f.indices) {
      const std::uint32_t i = ids[static_cast<std::size_t>(k)];
      c.indices.push_back(i);
      const Eigen::Vector3d p = frame.xyz[i].cast<double>();
      c.centroid += p;
      c.box.add(p);
    }
    c.centroid /= static_cast<double>(c.indices.size());
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace

void HumanSegmentationOptions::check() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v))
      throw InvalidArgument(std::string("human segmentation: ") + name + " must be > 0");
  };
  positive(cropRadius, "cropRadius");
  positive(cropBelow, "cropBelow");
  positive(cropAbove, "cropAbove");
  positive(groundDistance, "groundDistance");
  positive(minGroundExtent, "minGroundExtent");
  if (!(minGroundDepthStd >= 0))
    throw InvalidArgument("human segmentation: minGroundDepthStd must be >= 0");
  positive(clusterTolerance, "clusterTolerance");
  positive(maxClusterTolerance, "maxClusterTolerance");
  positive(maxCentroidOffset, "maxCentroidOffset");
  positive(maxHeight, "maxHeight");
  positive(maxHorizontalExtent, "maxHorizontalExtent");
  if (!(groundClearance >= 0) || !std::isfinite(groundClearance))
    throw InvalidArgument("human segmentation: groundClearance must be >= 0");
  if (!(groundMaxTiltDeg > 0 && groundMaxTiltDeg <= 90))
    throw InvalidArgument("human segmentation: groundMaxTiltDeg must be in (0, 90]");
  if (!(clusterTolerancePerMetre >= 0) || !std::isfinite(clusterTolerancePerMetre))
    throw InvalidArgument("human segmentation: clusterTolerancePerMetre must be >= 0");
  if (!(attachDistance >= 0) || !std::isfinite(attachDistance))
    throw InvalidArgument("human segmentation: attachDistance must be >= 0");
  if (maxGroundPlanes < 0)
    throw InvalidArgument("human segmentation: maxGroundPlanes must be >= 0");
  if (groundMinInliers < 3)
    throw InvalidArgument("human segmentation: groundMinInliers must be >= 3");
  if (minClusterSize < 1 || maxClusterSize < minClusterSize)
    throw InvalidArgument("human segmentation: need 1 <= minClusterSize <= maxClusterSize");
  if (minPoints < 1) throw InvalidArgument("human segmentation: minPoints must be >= 1");
  if (!(minHeight >= 0) || !(minHeight < maxHeight))
    throw InvalidArgument("human segmentation: need 0 <= minHeight < maxHeight");
}

void evaluateHumanSegment(const PointCloud& frame, const HumanSegmentationOptions& options,
                          HumanSegment& segment) {
  Box box;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t count = 0;
  auto add = [&](const Eigen::Vector3f& q) {
    if (!q.allFinite()) return;
    const Eigen::Vector3d p = q.cast<double>();
    sum += p;
    box.add(p);
    ++count;
  };
  for (const auto i : segment.indices) {
    if (i >= frame.size())
      throw InvalidArgument("human segment: point index " + std::to_string(i) +
                            " is outside the frame of " + std::to_string(frame.size()) + " points");
    add(frame.xyz[i]);
  }
  for (const auto& q : segment.added) add(q);
  segment.centroid =
      count ? Eigen::Vector3d(sum / static_cast<double>(count)) : Eigen::Vector3d::Zero();
  segment.reason = count ? implausibility(count, box, options) : "no points";
  segment.valid = segment.reason.empty();
}

HumanSegment segmentHuman(const PointCloud& frame, const Eigen::Vector3d& predicted,
                          const HumanSegmentationOptions& o,
                          const std::optional<Eigen::Vector3d>& sensorPosition) {
  o.check();
  // RANSAC finding no further plane is the normal end of the ground search, not an error for
  // the console (PCL prints one per call otherwise).
  static std::once_flag quiet;
  std::call_once(quiet, [] { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); });
  if (!predicted.allFinite())
    throw InvalidArgument("human segmentation: the predicted position is not finite");
  if (sensorPosition && !sensorPosition->allFinite())
    throw InvalidArgument("human segmentation: the sensor position is not finite");
  HumanSegment result;

  // Crop a vertical cylinder around the prediction.
  std::vector<std::uint32_t> cropped;
  const double r2 = o.cropRadius * o.cropRadius;
  const double zLo = predicted.z() - o.cropBelow, zHi = predicted.z() + o.cropAbove;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const Eigen::Vector3f& p = frame.xyz[i];
    if (!p.allFinite() || p.z() < zLo || p.z() > zHi) continue;
    const double dx = p.x() - predicted.x(), dy = p.y() - predicted.y();
    if (dx * dx + dy * dy <= r2) cropped.push_back(static_cast<std::uint32_t>(i));
  }
  result.croppedPoints = cropped.size();
  if (cropped.empty()) {
    result.reason = "no points within " + std::to_string(o.cropRadius) + " m of the prediction";
    return result;
  }

  // Remove the ground under the body (and anything below it).
  std::vector<std::uint32_t> above;
  above.reserve(cropped.size());
  double tolerance = o.clusterTolerance;
  if (sensorPosition)
    tolerance += o.clusterTolerancePerMetre * (predicted - *sensorPosition).norm();
  tolerance = std::min(tolerance, o.maxClusterTolerance);
  const std::vector<GroundPlane> planes =
      groundPlanesUnderBody(frame, cropped, predicted, tolerance, o);
  for (const auto i : cropped) {
    const Eigen::Vector3d p = frame.xyz[i].cast<double>();
    const bool ground = std::any_of(planes.begin(), planes.end(), [&](const GroundPlane& g) {
      return std::abs(g.signedDistance(p)) <= o.groundClearance;
    });
    if (!ground) above.push_back(i);
  }
  // Height of the main plane under the prediction: n.p + d = 0 solved for z.
  if (!planes.empty()) {
    const GroundPlane& g = planes.front();
    result.groundHeight =
        -(g.normal.x() * predicted.x() + g.normal.y() * predicted.y() + g.offset) / g.normal.z();
  }
  result.groundPlanes = planes.size();
  result.groundPoints = cropped.size() - above.size();

  std::vector<Cluster> clusters = clusterPoints(frame, above, tolerance, o);
  result.clusters = clusters.size();
  if (clusters.empty()) {
    result.reason = "no point cluster above the ground near the prediction";
    return result;
  }

  // The body: the nearest plausible cluster (else the nearest, reported as implausible).
  int best = -1, nearest = -1;
  double bestDist = 0, nearestDist = 0;
  for (int k = 0; k < static_cast<int>(clusters.size()); ++k) {
    const Cluster& c = clusters[k];
    const double d = horizontalDistance(c.centroid, predicted);
    if (d > o.maxCentroidOffset) continue;
    if (nearest < 0 || d < nearestDist) nearest = k, nearestDist = d;
    if (!implausibility(c.indices.size(), c.box, o).empty()) continue;
    if (best < 0 || d < bestDist) best = k, bestDist = d;
  }
  if (best < 0 && nearest < 0) {
    result.reason =
        "no cluster within " + std::to_string(o.maxCentroidOffset) + " m of the prediction";
    return result;
  }
  const int chosen = best >= 0 ? best : nearest;
  Cluster body = std::move(clusters[chosen]);

  // Pieces cut off by occlusion join the body when they touch its box and keep it plausible.
  if (best >= 0 && o.attachDistance > 0) {
    for (int k = 0; k < static_cast<int>(clusters.size()); ++k) {
      if (k == chosen) continue;
      const Cluster& c = clusters[k];
      if (body.box.gap(c.box) > o.attachDistance) continue;
      Box merged = body.box;
      merged.add(c.box);
      if (!implausibility(body.indices.size() + c.indices.size(), merged, o).empty()) continue;
      body.indices.insert(body.indices.end(), c.indices.begin(), c.indices.end());
      body.box = merged;
    }
  }
  std::sort(body.indices.begin(), body.indices.end());
  result.indices = std::move(body.indices);
  evaluateHumanSegment(frame, o, result);
  return result;
}

}  // namespace s4d::points
