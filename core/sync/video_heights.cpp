#include "core/sync/video_heights.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/base/error.h"

namespace s4d::sync {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double iou(const Box2d& a, const Box2d& b) {
  const double w = std::min(a.x2, b.x2) - std::max(a.x1, b.x1);
  const double h = std::min(a.y2, b.y2) - std::max(a.y1, b.y1);
  if (w <= 0 || h <= 0) return 0;
  const double inter = w * h;
  return inter / (a.area() + b.area() - inter);
}

double meanKeypointHeight(const VideoObservations& v, int frame, const Eigen::Isometry3d& w2c,
                          const Eigen::Vector3d& anchor, const VideoApexOptions& o) {
  if (frame >= static_cast<int>(v.keypoints.size()) || !v.keypoints[frame]) return kNaN;
  const CocoSkeleton& s = *v.keypoints[frame];
  double sum = 0;
  int n = 0;
  for (const int q : o.rigidKeypoints) {
    if (q < 0 || q >= kCocoJointCount || !(s[q].confidence >= o.minConfidence)) continue;
    const double z = liftedHeight(v.camera, w2c, {s[q].x, s[q].y}, anchor);
    if (!std::isfinite(z)) continue;
    sum += z;
    ++n;
  }
  return n >= o.minKeypoints ? sum / n : kNaN;
}

// Lifted height of keypoint q in `frame` (NaN when missing or below the confidence).
double keypointHeight(const VideoObservations& v, int frame, int q, const Eigen::Isometry3d& w2c,
                      const Eigen::Vector3d& anchor, const VideoApexOptions& o) {
  if (frame >= static_cast<int>(v.keypoints.size()) || !v.keypoints[frame]) return kNaN;
  if (q < 0 || q >= kCocoJointCount) return kNaN;
  const Keypoint2d& k = (*v.keypoints[frame])[q];
  if (!(k.confidence >= o.minConfidence)) return kNaN;
  return liftedHeight(v.camera, w2c, {k.x, k.y}, anchor);
}

double boxBottomHeight(const VideoObservations& v, int frame, const Eigen::Isometry3d& w2c,
                       const Eigen::Vector3d& anchor) {
  const auto& b = v.boxes[frame];
  if (!b || !(b->height() > 0)) return kNaN;
  // A box cut by the image's bottom row does not show the feet.
  if (v.camera.height > 0 && b->y2 >= v.camera.height - 1) return kNaN;
  return liftedHeight(v.camera, w2c, {0.5 * (b->x1 + b->x2), b->y2}, anchor);
}

}  // namespace

CameraPath::CameraPath(std::vector<double> times, std::vector<Eigen::Isometry3d> lidarToWorld,
                       const Eigen::Isometry3d& lidarToCamera)
    : times_(std::move(times)), lidarToCamera_(lidarToCamera) {
  if (times_.size() != lidarToWorld.size())
    throw InvalidArgument("CameraPath: " + std::to_string(times_.size()) + " times but " +
                          std::to_string(lidarToWorld.size()) + " poses");
  for (std::size_t i = 1; i < times_.size(); ++i)
    if (!(times_[i] > times_[i - 1]))
      throw InvalidArgument("CameraPath: times do not increase at pose " + std::to_string(i));
  for (const Eigen::Isometry3d& p : lidarToWorld) {
    rotations_.emplace_back(p.linear());
    rotations_.back().normalize();
    positions_.push_back(p.translation());
  }
  // Departure of each interval's step from its neighbours' mean, kept where it is the largest
  // of the three (the intervals beside a step depart by half of it).
  const std::size_t n = positions_.size();
  std::vector<double> departure(n > 1 ? n - 1 : 0, 0.0);
  for (std::size_t k = 1; k + 2 < n; ++k) {
    const Eigen::Vector3d before = positions_[k] - positions_[k - 1];
    const Eigen::Vector3d step = positions_[k + 1] - positions_[k];
    const Eigen::Vector3d after = positions_[k + 2] - positions_[k + 1];
    departure[k] = (step - 0.5 * (before + after)).norm();
  }
  kinks_.assign(departure.size(), 0.0);
  for (std::size_t k = 0; k < departure.size(); ++k) {
    const double left = k > 0 ? departure[k - 1] : 0, right = k + 1 < n - 1 ? departure[k + 1] : 0;
    if (departure[k] >= left && departure[k] >= right) kinks_[k] = departure[k];
  }
}

double CameraPath::poseKinkAt(double t) const {
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  if (it == times_.begin() || it == times_.end()) return 0;
  return kinks_[static_cast<std::size_t>(it - times_.begin()) - 1];
}

Eigen::Isometry3d CameraPath::worldToCamera(double t) const {
  if (times_.empty()) throw InvalidArgument("CameraPath: no poses");
  Eigen::Isometry3d lidarToWorld = Eigen::Isometry3d::Identity();
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  if (it == times_.begin() || it == times_.end()) {
    const std::size_t i = it == times_.begin() ? 0 : times_.size() - 1;
    lidarToWorld.linear() = rotations_[i].toRotationMatrix();
    lidarToWorld.translation() = positions_[i];
  } else {
    const std::size_t i = static_cast<std::size_t>(it - times_.begin());
    const double u = (t - times_[i - 1]) / (times_[i] - times_[i - 1]);
    lidarToWorld.linear() = rotations_[i - 1].slerp(u, rotations_[i]).toRotationMatrix();
    lidarToWorld.translation() = (1 - u) * positions_[i - 1] + u * positions_[i];
  }
  return lidarToCamera_ * lidarToWorld.inverse();
}

Eigen::Vector2d undistortPixel(const CameraIntrinsics& k, const Eigen::Vector2d& pixel) {
  const Eigen::Vector2d d((pixel.x() - k.cx) / k.fx, (pixel.y() - k.cy) / k.fy);
  Eigen::Vector2d p = d;
  for (int it = 0; it < 20; ++it) {
    const double x = p.x(), y = p.y(), r2 = x * x + y * y;
    const double radial = 1 + k.dist[0] * r2 + k.dist[1] * r2 * r2 + k.dist[4] * r2 * r2 * r2;
    const double dx = 2 * k.dist[2] * x * y + k.dist[3] * (r2 + 2 * x * x);
    const double dy = k.dist[2] * (r2 + 2 * y * y) + 2 * k.dist[3] * x * y;
    const Eigen::Vector2d next((d.x() - dx) / radial, (d.y() - dy) / radial);
    const bool done = (next - p).norm() < 1e-12;
    p = next;
    if (done) break;
  }
  return p;
}

double liftedHeight(const CameraIntrinsics& k, const Eigen::Isometry3d& worldToCamera,
                    const Eigen::Vector2d& pixel, const Eigen::Vector3d& anchor) {
  const Eigen::Vector2d n = undistortPixel(k, pixel);
  const Eigen::Matrix3d Rt = worldToCamera.linear().transpose();
  const Eigen::Vector3d centre = -Rt * worldToCamera.translation();
  const Eigen::Vector3d ray = Rt * Eigen::Vector3d(n.x(), n.y(), 1.0);
  Eigen::Vector3d normal = anchor - centre;
  normal.z() = 0;
  if (!(normal.norm() > 1e-6)) return kNaN;
  normal.normalize();
  const double along = normal.dot(ray);
  if (!(along > 1e-9)) return kNaN;
  const double s = normal.dot(anchor - centre) / along;
  return s > 0 ? (centre + s * ray).z() : kNaN;
}

VideoApex liftedVideoApex(const VideoObservations& v, const CameraPath& camera,
                          const PiecewiseClock& clock, const Eigen::Vector3d& anchor, double guess,
                          const VideoApexOptions& o) {
  VideoApex out;
  const double fps = v.camera.fps;
  if (!(fps > 0) || camera.empty() || v.boxes.empty()) return out;
  // Every frame the re-centred window may reach.
  const double reach = 2 * o.flight.halfWindow + 0.1;
  const int first = std::max(0, static_cast<int>(std::floor((guess - reach) * fps)));
  const int last = std::min(static_cast<int>(v.boxes.size()) - 1,
                            static_cast<int>(std::ceil((guess + reach) * fps)));
  if (last - first < 2) return out;
  std::vector<double> times, fromKeypoints, fromBoxes;
  std::vector<std::vector<double>> tracks(o.rigidKeypoints.size());
  int withKeypoints = 0, inWindow = 0;
  for (int j = first; j <= last; ++j) {
    const double t = j / fps;
    const double master = clock.toMaster(t);
    const Eigen::Isometry3d w2c = camera.worldToCamera(master);
    times.push_back(t);
    if (o.maxPoseKink > 0 && camera.poseKinkAt(master) > o.maxPoseKink) {
      fromKeypoints.push_back(kNaN);  // no trustworthy camera pose: a gap
      fromBoxes.push_back(kNaN);
      for (std::vector<double>& track : tracks) track.push_back(kNaN);
      continue;
    }
    fromKeypoints.push_back(meanKeypointHeight(v, j, w2c, anchor, o));
    fromBoxes.push_back(boxBottomHeight(v, j, w2c, anchor));
    for (std::size_t q = 0; q < tracks.size(); ++q)
      tracks[q].push_back(std::isfinite(fromKeypoints.back())
                              ? keypointHeight(v, j, o.rigidKeypoints[q], w2c, anchor, o)
                              : kNaN);
    if (std::abs(t - guess) <= o.flight.halfWindow && v.boxes[j]) {
      ++inWindow;
      withKeypoints += std::isfinite(fromKeypoints.back()) ? 1 : 0;
    }
  }
  if (inWindow == 0) return out;
  out.fromKeypoints = withKeypoints >= o.minKeypointShare * inWindow;
  const std::vector<double>& signal = out.fromKeypoints ? fromKeypoints : fromBoxes;
  if (!out.fromKeypoints || !o.keypointTracks) tracks.assign(1, signal);
  const double t = refineFlightApexTracks(times, tracks, guess, o.flight);
  for (std::size_t i = 0; i < times.size(); ++i)
    if (std::abs(times[i] - t) <= o.flight.halfWindow && std::isfinite(signal[i])) ++out.samples;
  // refineFlightApex hands the guess back when it cannot fit.
  out.valid = out.samples >= o.flight.minSamples && t != guess && std::abs(t - guess) <= o.maxShift;
  out.time = t;
  return out;
}

std::vector<std::optional<CocoSkeleton>> performerKeypoints(
    const std::vector<std::optional<Box2d>>& performerBoxes,
    const std::vector<Detection>& candidates) {
  std::vector<std::optional<CocoSkeleton>> out(performerBoxes.size());
  std::vector<double> best(performerBoxes.size(), 0.5);
  for (const Detection& d : candidates) {
    if (!d.hasKeypoints || d.frame < 0 || d.frame >= static_cast<int>(performerBoxes.size()))
      continue;
    const auto& box = performerBoxes[d.frame];
    if (!box) continue;
    const double o = iou(d.box, *box);
    if (o > best[d.frame]) {
      best[d.frame] = o;
      out[d.frame] = d.keypoints;
    }
  }
  return out;
}

}  // namespace s4d::sync
