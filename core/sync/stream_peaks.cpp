#include "core/sync/stream_peaks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <Eigen/Dense>

#include "core/base/error.h"
#include "core/sync/peak_detection.h"

namespace s4d::sync {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Curvature (-2 x the quadratic coefficient) of a least-squares parabola through the finite
// samples within halfWindow of `index`; NaN with fewer than four samples.
double flightCurvature(const std::vector<double>& times, const std::vector<double>& signal,
                       std::size_t index, double halfWindow) {
  double s[5] = {0, 0, 0, 0, 0}, r[3] = {0, 0, 0};
  int n = 0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double x = times[i] - times[index];
    if (std::abs(x) > halfWindow || !std::isfinite(signal[i])) continue;
    double p = 1;
    for (int k = 0; k < 5; ++k, p *= x) s[k] += p;
    r[0] += signal[i];
    r[1] += x * signal[i];
    r[2] += x * x * signal[i];
    ++n;
  }
  if (n < 4) return kNaN;
  Eigen::Matrix3d A;
  A << s[0], s[1], s[2], s[1], s[2], s[3], s[2], s[3], s[4];
  const Eigen::Vector3d c = A.colPivHouseholderQr().solve(Eigen::Vector3d(r[0], r[1], r[2]));
  return -2 * c(2);
}

std::vector<PeakCandidate> candidates(const std::vector<double>& times,
                                      const std::vector<double>& signal, double minProminence,
                                      double halfWindow, double curvature,
                                      double flightHalfWindow) {
  PeakFindOptions find;
  find.minProminence = minProminence;
  find.minSeparation = 2 * halfWindow;
  std::vector<PeakCandidate> out;
  for (const SignalPeak& p : findPeaks(times, signal, find)) {
    // A flight is ballistic: strides, stairs and crouches curve differently.
    const double k = flightCurvature(times, signal, p.index, halfWindow);
    if (!(k > 0.4 * curvature && k < 2.5 * curvature)) continue;
    PeakRefineOptions refine;
    refine.halfWindow = halfWindow;
    refine.knownCurvature = curvature;
    PeakCandidate c;
    c.time = refinePeakTime(times, signal, p.index, refine);
    if (flightHalfWindow > 0) {
      FlightApexOptions flight;
      flight.halfWindow = flightHalfWindow;
      flight.curvature = curvature;
      c.time = refineFlightApex(times, signal, c.time, flight);
    }
    c.prominence = p.prominence;
    // Coverage: finite samples in the window over the samples there.
    int total = 0, finite = 0;
    for (std::size_t i = 0; i < times.size(); ++i)
      if (std::abs(times[i] - times[p.index]) <= halfWindow) {
        ++total;
        finite += std::isfinite(signal[i]) ? 1 : 0;
      }
    const double coverage = total ? double(finite) / total : 0;
    c.score = coverage * std::min(1.0, p.prominence / (2 * minProminence));
    out.push_back(c);
  }
  return out;
}

double iou(const Box2d& a, const Box2d& b) {
  const double w = std::min(a.x2, b.x2) - std::max(a.x1, b.x1);
  const double h = std::min(a.y2, b.y2) - std::max(a.y1, b.y1);
  if (w <= 0 || h <= 0) return 0;
  const double inter = w * h;
  return inter / (a.area() + b.area() - inter);
}
}  // namespace

std::vector<double> lidarFootSignal(const std::vector<std::vector<Eigen::Vector3f>>& points,
                                    int minPoints, double footBand) {
  std::vector<double> low(points.size(), kNaN);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (static_cast<int>(points[i].size()) < minPoints) continue;
    float z = std::numeric_limits<float>::infinity();
    for (const Eigen::Vector3f& p : points[i])
      if (std::isfinite(p.z())) z = std::min(z, p.z());
    if (!std::isfinite(z)) continue;
    low[i] = z;
    if (!(footBand > 0)) continue;
    double sum = 0;
    int n = 0;
    for (const Eigen::Vector3f& p : points[i])
      if (p.z() <= z + footBand) {  // NaN compares false
        sum += p.z();
        ++n;
      }
    low[i] = sum / n;
  }
  return low;
}

std::vector<double> videoFootSignal(const std::vector<std::optional<Box2d>>& boxes,
                                    int imageHeight) {
  std::vector<double> heights;
  for (const auto& b : boxes)
    if (b && b->height() > 0 && std::isfinite(b->height())) heights.push_back(b->height());
  std::vector<double> signal(boxes.size(), kNaN);
  if (heights.empty()) return signal;
  std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
  const double bodyPx = heights[heights.size() / 2];
  // Image rows grow downwards: the feet rising is -y2.
  for (std::size_t j = 0; j < boxes.size(); ++j) {
    const auto& b = boxes[j];
    if (!b || !(b->height() > 0)) continue;
    const bool clipped = imageHeight > 0 && b->y2 >= imageHeight - 1;
    signal[j] = -(clipped ? b->y1 + bodyPx : b->y2) / bodyPx;
  }
  return signal;
}

std::vector<PeakCandidate> lidarJumpCandidates(
    const std::vector<double>& times, const std::vector<std::vector<Eigen::Vector3f>>& points,
    const LidarPeakOptions& options) {
  if (times.size() != points.size())
    throw InvalidArgument("lidarJumpCandidates: " + std::to_string(times.size()) + " times but " +
                          std::to_string(points.size()) + " point sets");
  const std::vector<double> low = lidarFootSignal(points, options.minPoints, options.footBand);
  std::vector<double> high(times.size(), kNaN);
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (static_cast<int>(points[i].size()) < options.minPoints) continue;
    float top = -std::numeric_limits<float>::infinity();
    for (const Eigen::Vector3f& p : points[i])
      if (std::isfinite(p.z())) top = std::max(top, p.z());
    if (std::isfinite(top)) high[i] = top;
  }
  std::vector<PeakCandidate> out = candidates(times, low, options.minProminence, options.halfWindow,
                                              options.gravity, options.flightHalfWindow);
  // The top of the body where the feet are hidden (occluded legs): half the score.
  const std::vector<PeakCandidate> fromTop =
      candidates(times, high, options.minProminence, options.halfWindow, options.gravity,
                 options.flightHalfWindow);
  for (PeakCandidate c : fromTop) {
    bool near = false;
    for (const PeakCandidate& f : out)
      near = near || std::abs(f.time - c.time) < 2 * options.halfWindow;
    if (near) continue;
    c.score *= 0.5;
    out.push_back(c);
  }
  std::sort(out.begin(), out.end(),
            [](const PeakCandidate& a, const PeakCandidate& b) { return a.time < b.time; });
  return out;
}

std::vector<PeakCandidate> videoJumpCandidates(const std::vector<double>& times,
                                               const std::vector<std::optional<Box2d>>& boxes,
                                               const VideoPeakOptions& options) {
  if (times.size() != boxes.size())
    throw InvalidArgument("videoJumpCandidates: " + std::to_string(times.size()) + " times but " +
                          std::to_string(boxes.size()) + " boxes");
  const std::vector<double> signal = videoFootSignal(boxes, options.imageHeight);
  return candidates(times, signal, options.minProminence, options.halfWindow,
                    9.81 / options.bodyHeight, options.flightHalfWindow);
}

std::vector<std::optional<Box2d>> performerBoxes(const std::vector<Detection>& detections,
                                                 const std::vector<std::pair<int, Box2d>>& hints,
                                                 int frameCount) {
  std::multimap<int, const Detection*> byFrame;
  std::map<int, double> trackScore;
  for (const Detection& d : detections) {
    byFrame.emplace(d.frame, &d);
    if (hints.empty()) trackScore[d.trackId] += 1;
  }
  // Per track: the hinted frames it has a box in, and those where its box is the performer's.
  std::map<int, int> hinted, agreed;
  for (const auto& [frame, box] : hints) {
    auto [a, b] = byFrame.equal_range(frame);
    for (auto it = a; it != b; ++it) {
      const int id = it->second->trackId;
      ++hinted[id];
      const double o = iou(it->second->box, box);
      if (o > 0.5) {
        trackScore[id] += o;
        ++agreed[id];
      }
    }
  }
  // With hints, a track is the performer's when most of its hinted frames agree (the tracker
  // switches identities, so a late, short track is as much the performer's as the longest;
  // a passer-by crossing the performer agrees in a few of its frames only). Without hints,
  // the tracks holding at least a tenth of the longest track's boxes.
  double bestScore = 0;
  for (const auto& [id, s] : trackScore) bestScore = std::max(bestScore, s);
  const auto belongs = [&](int id, double score) {
    if (bestScore <= 0) return false;
    if (hints.empty()) return score >= 0.1 * bestScore;
    const int agree = agreed[id];
    return agree >= 2 && 2 * agree >= hinted[id];
  };
  std::vector<std::optional<Box2d>> out(std::max(0, frameCount));
  std::vector<double> chosen(out.size(), -1);
  for (const Detection& d : detections) {
    if (d.frame < 0 || d.frame >= frameCount || d.trackId < 0) continue;
    const auto it = trackScore.find(d.trackId);
    if (it == trackScore.end() || !belongs(d.trackId, it->second)) continue;
    if (it->second > chosen[d.frame]) {
      chosen[d.frame] = it->second;
      out[d.frame] = d.box;
    }
  }
  return out;
}

}  // namespace s4d::sync
