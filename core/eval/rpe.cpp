#include "core/eval/rpe.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "core/base/error.h"

namespace s4d::eval {
namespace {

PosePairs pairsByIndex(std::size_t n, std::size_t delta, bool allPairs) {
  PosePairs pairs;
  if (allPairs) {
    for (std::size_t i = 0; i + delta < n; ++i) pairs.emplace_back(i, i + delta);
  } else {
    for (std::size_t i = 0; i + delta < n; i += delta) pairs.emplace_back(i, i + delta);
  }
  return pairs;
}

PosePairs pairsByPath(const Trajectory& poses, double delta, double tolerance, bool allPairs) {
  PosePairs pairs;
  const std::size_t n = poses.size();
  if (allPairs) {
    // Accumulated path length from the first pose; the nearest-to-delta j after i is found
    // by bisection since the lengths never decrease (evo scans with argmin: same pick,
    // ties to the earlier pose).
    std::vector<double> along(n, 0.0);
    for (std::size_t i = 1; i < n; ++i)
      along[i] = along[i - 1] + (poses[i].translation - poses[i - 1].translation).norm();
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const double wanted = along[i] + delta;
      auto it = std::lower_bound(along.begin() + static_cast<long>(i) + 1, along.end(), wanted);
      std::size_t best = static_cast<std::size_t>(it - along.begin());
      if (best == n) best = n - 1;
      auto distance = [&](std::size_t j) { return std::abs((along[j] - along[i]) - delta); };
      if (best + 1 < n && distance(best + 1) < distance(best)) best = best + 1;  // rounding
      if (best > i + 1 && distance(best - 1) <= distance(best)) best = best - 1;
      while (best > i + 1 && along[best - 1] == along[best]) --best;
      if (distance(best) > tolerance) continue;
      pairs.emplace_back(i, best);
    }
  } else {
    std::vector<std::size_t> ids;
    double path = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 0) path += (poses[i].translation - poses[i - 1].translation).norm();
      if (path >= delta) {
        ids.push_back(i);
        path = 0.0;
      }
    }
    for (std::size_t k = 0; k + 1 < ids.size(); ++k) pairs.emplace_back(ids[k], ids[k + 1]);
  }
  return pairs;
}

}  // namespace

PosePairs findPosePairs(const Trajectory& poses, const RpeOptions& options) {
  if (!(options.delta >= 0) || !std::isfinite(options.delta))
    throw InvalidArgument("RPE: delta must be a positive number");
  if (options.unit == DeltaUnit::Frames) {
    if (options.delta != std::floor(options.delta) || options.delta < 1)
      throw InvalidArgument("RPE: delta must be a positive integer for delta unit frames");
    return pairsByIndex(poses.size(), static_cast<std::size_t>(options.delta), options.allPairs);
  }
  return pairsByPath(poses, options.delta, options.delta * options.relativeDeltaTolerance,
                     options.allPairs);
}

RpeResult computeRpe(const Trajectory& reference, Trajectory estimate, const RpeOptions& options) {
  if (reference.empty() || reference.size() != estimate.size())
    throw InvalidArgument("RPE: the reference has " + std::to_string(reference.size()) +
                          " poses and the estimate " + std::to_string(estimate.size()) +
                          "; they must be associated and non-empty");
  RpeResult r;
  r.alignment = alignTrajectory(estimate, reference, options.alignment);
  r.pairs = findPosePairs(options.pairsFromReference ? reference : estimate, options);
  if (r.pairs.empty()) {
    std::ostringstream m;
    m << "RPE: delta = " << options.delta << " ("
      << (options.unit == DeltaUnit::Frames ? "frames" : "m")
      << ") produced an empty index list - try lower values or a less strict tolerance";
    throw InvalidArgument(m.str());
  }
  r.errors.reserve(r.pairs.size());
  for (const auto& [i, j] : r.pairs) {
    const Eigen::Isometry3d q = reference[i].isometry().inverse() * reference[j].isometry();
    const Eigen::Isometry3d p = estimate[i].isometry().inverse() * estimate[j].isometry();
    const Eigen::Isometry3d e = q.inverse() * p;
    r.errors.push_back(poseError(e.linear(), e.translation(), options.relation));
  }
  r.statistics = computeStatistics(r.errors);
  return r;
}

}  // namespace s4d::eval
