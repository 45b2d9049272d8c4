#include "core/sequence/lidar_timeline.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace s4d {

double medianFramePeriod(const std::vector<double>& sortedTimes) {
  if (sortedTimes.size() < 2) return 0.05;
  std::vector<double> steps;  // a sample of the steps is enough for their median
  const std::size_t stride = std::max<std::size_t>(1, sortedTimes.size() / 512);
  for (std::size_t i = 1; i < sortedTimes.size(); i += stride)
    steps.push_back(sortedTimes[i] - sortedTimes[i - 1]);
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const double p = steps[steps.size() / 2];
  return p > 0 ? p : 0.05;
}

std::string LidarTimeline::gapText(std::size_t listed) const {
  if (gaps.empty()) return {};
  std::string s = std::to_string(gaps.size()) + (gaps.size() == 1 ? " gap: " : " gaps: ");
  for (std::size_t i = 0; i < gaps.size() && i < listed; ++i) {
    char t[64];
    std::snprintf(t, sizeof t, "%.3f", times[gaps[i]]);
    s += (i ? ", frame " : "frame ") + std::to_string(gaps[i]) + " (t=" + t + ")";
  }
  if (gaps.size() > listed) s += ", ...";
  return s;
}

double framePairingTolerance(double period) {
  return std::max(0.002, 0.25 * period);
}

namespace {

// Slots from the files' own times: a step of about k periods (k >= 2) means k-1 frames lost.
LidarTimeline slotsFromFiles(const std::vector<double>& fileTimes) {
  LidarTimeline t;
  t.period = medianFramePeriod(fileTimes);
  t.tolerance = framePairingTolerance(t.period);
  for (std::size_t i = 0; i < fileTimes.size(); ++i) {
    if (i > 0) {
      const double step = fileTimes[i] - fileTimes[i - 1];
      if (step <= t.tolerance) {  // the same frame twice: it takes no second slot
        t.unmatchedFiles.push_back(i);
        continue;
      }
      const long missing = std::lround(step / t.period) - 1;
      for (long k = 1; k <= missing; ++k) {
        t.gaps.push_back(t.times.size());
        t.times.push_back(fileTimes[i - 1] + step * double(k) / double(missing + 1));
        t.fileOfSlot.push_back(-1);
      }
    }
    t.times.push_back(fileTimes[i]);
    t.fileOfSlot.push_back(std::ptrdiff_t(i));
  }
  return t;
}

}  // namespace

LidarTimeline pairLidarFrames(const std::vector<double>& fileTimes, const Trajectory& trajectory) {
  if (trajectory.empty()) return slotsFromFiles(fileTimes);
  LidarTimeline t;
  for (const auto& p : trajectory) t.times.push_back(p.time);
  t.period = medianFramePeriod(t.times);
  t.tolerance = framePairingTolerance(t.period);
  t.fileOfSlot.assign(t.times.size(), -1);
  for (std::size_t i = 0; i < fileTimes.size(); ++i) {
    const double ft = fileTimes[i];
    const auto it = std::lower_bound(t.times.begin(), t.times.end(), ft);
    std::size_t best = t.times.size();
    double bestDistance = t.tolerance;
    for (auto c = it == t.times.begin() ? it : it - 1; c != t.times.end() && c <= it; ++c) {
      const double d = std::abs(*c - ft);
      if (d <= bestDistance) {
        bestDistance = d;
        best = std::size_t(c - t.times.begin());
      }
    }
    if (best == t.times.size() || t.fileOfSlot[best] >= 0) {
      t.unmatchedFiles.push_back(i);  // no pose at this time, or the slot's frame came already
      continue;
    }
    t.fileOfSlot[best] = std::ptrdiff_t(i);
  }
  for (std::size_t s = 0; s < t.fileOfSlot.size(); ++s)
    if (t.fileOfSlot[s] < 0) t.gaps.push_back(s);
  return t;
}

}  // namespace s4d
