#include "core/sync/jump_peaks.h"

#include <algorithm>
#include <cmath>

#include "core/base/error.h"
#include "core/body/lbs.h"
#include "core/sync/peak_detection.h"

namespace s4d::sync {
namespace {
constexpr int kLeftAnkle = 7, kRightAnkle = 8;

double medianStep(const std::vector<double>& t) {
  std::vector<double> d;
  d.reserve(t.size());
  for (std::size_t i = 1; i < t.size(); ++i) d.push_back(t[i] - t[i - 1]);
  if (d.empty()) return 0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}
}  // namespace

FootHeights computeFootHeights(const BodyModel& model, const SmplMotion& motion) {
  if (motion.poses.size() != motion.trans.size())
    throw InvalidArgument("computeFootHeights: " + std::to_string(motion.poses.size()) +
                          " poses but " + std::to_string(motion.trans.size()) + " translations");
  const std::size_t n = motion.size();
  FootHeights out;
  if (!motion.times.empty()) {
    if (motion.times.size() != n)
      throw InvalidArgument("computeFootHeights: times and poses differ in length");
    out.times = motion.times;
  } else {
    if (!(motion.framerate > 0) || !std::isfinite(motion.framerate))
      throw InvalidArgument("computeFootHeights: the motion has neither times nor a framerate");
    out.times.resize(n);
    for (std::size_t k = 0; k < n; ++k) out.times[k] = k / motion.framerate;
  }
  const ShapedBody shaped = shapeBody(model, motion.betas);
  out.left.resize(n);
  out.right.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const JointTransforms jt = poseJoints(model, shaped.joints, motion.poses[k], motion.trans[k]);
    out.left[k] = jt.position[kLeftAnkle].z();
    out.right[k] = jt.position[kRightAnkle].z();
  }
  return out;
}

std::vector<JumpPeak> detectJumpPeaks(const FootHeights& feet, const JumpPeakOptions& options) {
  if (feet.left.size() != feet.times.size() || feet.right.size() != feet.times.size())
    throw InvalidArgument("detectJumpPeaks: foot heights and times differ in length");
  std::vector<JumpPeak> jumps;
  if (feet.times.size() < 3) return jumps;
  PeakFindOptions find;
  find.minProminence = options.minProminence;
  const std::vector<SignalPeak> left = findPeaks(feet.times, feet.left, find);
  const std::vector<SignalPeak> right = findPeaks(feet.times, feet.right, find);
  std::vector<double> mean(feet.times.size());
  for (std::size_t k = 0; k < mean.size(); ++k) mean[k] = 0.5 * (feet.left[k] + feet.right[k]);
  const double step = medianStep(feet.times);
  const double maxLag = options.maxFootLagFrames * step * (1 + 1e-6);
  std::size_t r = 0;
  for (const SignalPeak& l : left) {
    // The right-foot peak nearest in time to this left-foot peak.
    while (r + 1 < right.size() && right[r + 1].time <= l.time) ++r;
    const SignalPeak* best = nullptr;
    for (std::size_t c = r; c < std::min(right.size(), r + 2); ++c)
      if (!best || std::abs(right[c].time - l.time) < std::abs(best->time - l.time))
        best = &right[c];
    if (!best || std::abs(best->time - l.time) > maxLag) continue;
    if (std::abs(best->value - l.value) >= options.maxHeightDifference) continue;
    std::size_t a = std::min(l.index, best->index), b = std::max(l.index, best->index);
    std::size_t top = a;
    for (std::size_t k = a; k <= b; ++k)
      if (mean[k] > mean[top]) top = k;
    JumpPeak j;
    PeakRefineOptions refine;
    refine.halfWindow = options.refineHalfWindow;
    j.time = refinePeakTime(feet.times, mean, top, refine);
    if (options.flightHalfWindow > 0) {
      FlightApexOptions flight;
      flight.halfWindow = options.flightHalfWindow;
      flight.curvature = options.gravity;
      j.time = refineFlightApex(feet.times, mean, j.time, flight);
    }
    j.leftTime = l.time;
    j.rightTime = best->time;
    j.height = 0.5 * (l.value + best->value);
    j.prominence = std::min(l.prominence, best->prominence);
    if (!jumps.empty() && std::abs(jumps.back().time - j.time) < maxLag) continue;
    jumps.push_back(j);
  }
  return jumps;
}

}  // namespace s4d::sync
