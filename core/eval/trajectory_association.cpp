#include "core/eval/trajectory_association.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/base/error.h"

namespace s4d::eval {
namespace {

// For each stamp of `shortStamps`, the index of the nearest (longStamps + offset) with
// numpy argmin's tie rule (first minimum), or -1 when farther than maxDiff. The difference
// is formed as evo forms it: |(long + offset) - short|.
std::vector<long> nearestIndices(const std::vector<double>& shortStamps,
                                 const std::vector<double>& longStamps, double offset,
                                 double maxDiff) {
  std::vector<double> shifted(longStamps.size());
  for (std::size_t i = 0; i < longStamps.size(); ++i) shifted[i] = longStamps[i] + offset;
  const bool sorted = std::is_sorted(shifted.begin(), shifted.end());
  std::vector<long> out(shortStamps.size(), -1);
  for (std::size_t k = 0; k < shortStamps.size(); ++k) {
    const double s = shortStamps[k];
    std::size_t best = 0;
    if (sorted) {
      // Nearest is at lower_bound or just before it; walk back over equal stamps so the
      // first of them wins, as argmin does.
      auto it = std::lower_bound(shifted.begin(), shifted.end(), s);
      std::size_t hi = static_cast<std::size_t>(it - shifted.begin());
      if (hi == shifted.size()) hi = shifted.size() - 1;
      best = hi;
      if (hi > 0 && std::abs(shifted[hi - 1] - s) <= std::abs(shifted[hi] - s)) best = hi - 1;
      while (best > 0 && shifted[best - 1] == shifted[best]) --best;
    } else {
      double bestDiff = std::abs(shifted[0] - s);
      for (std::size_t i = 1; i < shifted.size(); ++i) {
        const double d = std::abs(shifted[i] - s);
        if (d < bestDiff) {
          bestDiff = d;
          best = i;
        }
      }
    }
    if (std::abs(shifted[best] - s) <= maxDiff) out[k] = static_cast<long>(best);
  }
  return out;
}

std::vector<double> timesOf(const Trajectory& t) {
  std::vector<double> out(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) out[i] = t[i].time;
  return out;
}

}  // namespace

AssociatedTrajectories associateByTime(const Trajectory& reference, const Trajectory& estimate,
                                       const AssociationOptions& options) {
  if (!(options.maxTimeDifference >= 0) || !std::isfinite(options.estimateTimeOffset))
    throw InvalidArgument(
        "time association: max time difference must be >= 0 and the offset "
        "finite");
  AssociatedTrajectories out;
  if (!reference.empty() && !estimate.empty()) {
    // evo: the estimate is "second"; it is the long one only when strictly longer.
    const bool estimateLonger = estimate.size() > reference.size();
    const Trajectory& longer = estimateLonger ? estimate : reference;
    const Trajectory& shorter = estimateLonger ? reference : estimate;
    const double offset = estimateLonger ? options.estimateTimeOffset : -options.estimateTimeOffset;
    const std::vector<long> match =
        nearestIndices(timesOf(shorter), timesOf(longer), offset, options.maxTimeDifference);
    for (std::size_t k = 0; k < match.size(); ++k) {
      if (match[k] < 0) continue;
      const std::size_t l = static_cast<std::size_t>(match[k]);
      const std::size_t refIndex = estimateLonger ? k : l;
      const std::size_t estIndex = estimateLonger ? l : k;
      out.referenceIndices.push_back(refIndex);
      out.estimateIndices.push_back(estIndex);
    }
  }
  if (out.referenceIndices.empty())
    throw InvalidArgument(
        "found no matching timestamps between reference and estimate with "
        "max. time diff " +
        std::to_string(options.maxTimeDifference) + " (s) and time offset " +
        std::to_string(options.estimateTimeOffset) + " (s)");
  out.reference.reserve(out.referenceIndices.size());
  out.estimate.reserve(out.estimateIndices.size());
  for (std::size_t k = 0; k < out.referenceIndices.size(); ++k) {
    out.reference.push_back(reference[out.referenceIndices[k]]);
    out.estimate.push_back(estimate[out.estimateIndices[k]]);
  }
  return out;
}

}  // namespace s4d::eval
