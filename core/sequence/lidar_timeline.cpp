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

int nearestTimeWithin(const std::vector<double>& sortedTimes, double t, double tolerance) {
  if (sortedTimes.empty() || !std::isfinite(t)) return -1;
  const auto it = std::lower_bound(sortedTimes.begin(), sortedTimes.end(), t);
  std::size_t i = static_cast<std::size_t>(it - sortedTimes.begin());
  if (i == sortedTimes.size() ||
      (i > 0 && std::abs(sortedTimes[i - 1] - t) <= std::abs(sortedTimes[i] - t)))
    --i;
  return std::abs(sortedTimes[i] - t) <= tolerance ? static_cast<int>(i) : -1;
}

std::string frameTimeText(double seconds) {
  char text[64];
  std::snprintf(text, sizeof text, "%.3f", seconds);
  return text;
}

std::string LidarTimeline::gapText(std::size_t listed) const {
  if (gaps.empty()) return {};
  std::string s = std::to_string(gaps.size()) + (gaps.size() == 1 ? " gap: " : " gaps: ");
  for (std::size_t i = 0; i < gaps.size() && i < listed; ++i)
    s += (i ? ", frame " : "frame ") + std::to_string(gaps[i]) +
         " (t=" + frameTimeText(times[gaps[i]]) + ")";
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
    const int slot = nearestTimeWithin(t.times, fileTimes[i], t.tolerance);
    if (slot < 0 || t.fileOfSlot[std::size_t(slot)] >= 0) {
      t.unmatchedFiles.push_back(i);  // no pose at this time, or the slot's frame came already
      continue;
    }
    t.fileOfSlot[std::size_t(slot)] = std::ptrdiff_t(i);
  }
  for (std::size_t s = 0; s < t.fileOfSlot.size(); ++s)
    if (t.fileOfSlot[s] < 0) t.gaps.push_back(s);
  return t;
}

}  // namespace s4d
