#include "core/fit/foot_metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/base/error.h"
#include "core/body/body_parts.h"
#include "core/body/lbs.h"

namespace s4d::fit {

FootMetrics footMetrics(const BodyModel& model, const SmplMotion& motion, const SceneIndex& scene,
                        const FootMetricOptions& options) {
  const std::size_t n = motion.size();
  if (motion.trans.size() != n || motion.times.size() != n)
    throw InvalidArgument("foot metrics: poses, trans and times differ in length");
  const FootVertexSets feet = findFootVertices(model);
  const std::array<const std::vector<int>*, 4> sets = {&feet.leftHeel, &feet.leftToe,
                                                       &feet.rightHeel, &feet.rightToe};
  struct SetState {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    bool contact = false;
  };
  std::vector<std::array<SetState, 4>> state(n);
  std::vector<double> depth(n, std::nan(""));
  LbsOptions lbs;
  forEachBodyFrame(model, motion, lbs,
                   [&](std::size_t i, const JointMatrix&, const VertexMatrix& v) {
                     double deepest = 0;
                     bool measured = false;
                     for (int s = 0; s < 4; ++s) {
                       double lowest = std::numeric_limits<double>::infinity();
                       Eigen::Vector3d c = Eigen::Vector3d::Zero();
                       for (const int id : *sets[s]) {
                         const Eigen::Vector3d p = v.row(id).transpose();
                         c += p;
                         const auto plane = scene.localPlane(p, options.planeRadius);
                         if (!plane) continue;
                         const double h = plane->signedDistance(p);
                         measured = true;
                         lowest = std::min(lowest, h);
                         deepest = std::max(deepest, -h);
                       }
                       if (!sets[s]->empty()) c /= double(sets[s]->size());
                       state[i][s].centroid = c;
                       state[i][s].contact = lowest < options.contactHeight;
                     }
                     if (measured) depth[i] = deepest;
                   });
  FootMetrics m;
  double speedSum = 0, depthSum = 0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double dt = motion.times[i + 1] - motion.times[i];
    if (!(dt > 0)) continue;
    for (int s = 0; s < 4; ++s) {
      if (!state[i][s].contact || !state[i + 1][s].contact) continue;
      const Eigen::Vector3d d = state[i + 1][s].centroid - state[i][s].centroid;
      speedSum += std::hypot(d.x(), d.y()) / dt;
      ++m.contactPairs;
    }
  }
  for (const double d : depth) {
    if (std::isnan(d)) continue;
    depthSum += d;
    m.penetrationMax = std::max(m.penetrationMax, d);
    ++m.framesMeasured;
  }
  if (m.contactPairs) m.skatingSpeed = speedSum / m.contactPairs;
  if (m.framesMeasured) m.penetrationMean = depthSum / m.framesMeasured;
  return m;
}

}  // namespace s4d::fit
