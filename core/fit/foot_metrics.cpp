#include "core/fit/foot_metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/base/error.h"
#include "core/body/body_parts.h"
#include "core/body/lbs.h"

namespace s4d::fit {
namespace {

constexpr int kSets = 4;  // left heel, left toe, right heel, right toe

struct SoleState {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double lowest = std::numeric_limits<double>::infinity();  // signed height, m
};

struct FrameFeet {
  std::array<SoleState, kSets> soles;
  double depth = 0;       // deepest vertex below the surface, m (>= 0)
  bool measured = false;  // some foot vertex had a surface under it
};

std::vector<FrameFeet> measureFeet(const BodyModel& model, const SmplMotion& motion,
                                   const FloorHeight& floor) {
  const FootVertexSets feet = findFootVertices(model);
  const std::array<const std::vector<int>*, kSets> sets = {&feet.leftHeel, &feet.leftToe,
                                                           &feet.rightHeel, &feet.rightToe};
  std::vector<FrameFeet> out(motion.size());
  forEachBodyFrame(model, motion, LbsOptions{},
                   [&](std::size_t i, const JointMatrix&, const VertexMatrix& v) {
                     FrameFeet& f = out[i];
                     for (int s = 0; s < kSets; ++s) {
                       SoleState& sole = f.soles[s];
                       for (const int id : *sets[s]) {
                         const Eigen::Vector3d p = v.row(id).transpose();
                         sole.centroid += p;
                         if (const auto z = floor.at(p)) {
                           sole.lowest = std::min(sole.lowest, p.z() - *z);
                           f.measured = true;
                         }
                         if (const auto d = floor.depth(p)) {
                           f.depth = std::max(f.depth, *d);
                           f.measured = true;
                         }
                       }
                       if (!sets[s]->empty()) sole.centroid /= double(sets[s]->size());
                     }
                   });
  return out;
}

double horizontalStep(const SoleState& a, const SoleState& b) {
  const Eigen::Vector3d d = b.centroid - a.centroid;
  return std::hypot(d.x(), d.y());
}

}  // namespace

FootMetrics footMetrics(const BodyModel& model, const SmplMotion& motion, const FloorHeight& floor,
                        const FootMetricOptions& options, const SmplMotion* contactReference) {
  const std::size_t n = motion.size();
  if (motion.trans.size() != n || motion.times.size() != n)
    throw InvalidArgument("foot metrics: poses, trans and times differ in length");
  if (contactReference && (contactReference->size() != n || contactReference->trans.size() != n))
    throw InvalidArgument("foot metrics: the contact reference has another frame count");
  const std::vector<FrameFeet> feet = measureFeet(model, motion, floor);
  const std::vector<FrameFeet> refFeet =
      contactReference ? measureFeet(model, *contactReference, floor) : std::vector<FrameFeet>{};
  const std::vector<FrameFeet>& ref = contactReference ? refFeet : feet;

  FootMetrics m;
  double speedSum = 0, stepSum = 0;
  int sliding = 0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double dt = motion.times[i + 1] - motion.times[i];
    if (!(dt > 0)) continue;
    for (int s = 0; s < kSets; ++s) {
      const SoleState &r0 = ref[i].soles[s], &r1 = ref[i + 1].soles[s];
      const bool low = r0.lowest <= options.contactHeight && r1.lowest <= options.contactHeight;
      if (!low || horizontalStep(r0, r1) / dt >= options.stillSpeed) continue;
      const double step = horizontalStep(feet[i].soles[s], feet[i + 1].soles[s]);
      stepSum += step;
      speedSum += step / dt;
      sliding += step / dt > options.slideSpeed;
      ++m.contactPairs;
    }
  }
  if (m.contactPairs) {
    m.skatingSpeed = speedSum / m.contactPairs;
    m.skatingPerFrame = stepSum / m.contactPairs;
    m.slidingFraction = double(sliding) / m.contactPairs;
  }
  double depthSum = 0;
  int penetrating = 0;
  for (const FrameFeet& f : feet) {
    if (!f.measured) continue;
    depthSum += f.depth;
    m.penetrationMax = std::max(m.penetrationMax, f.depth);
    penetrating += f.depth > options.penetrationDepth;
    ++m.framesMeasured;
  }
  if (m.framesMeasured) {
    m.penetrationMean = depthSum / m.framesMeasured;
    m.penetratingFraction = double(penetrating) / m.framesMeasured;
  }
  return m;
}

}  // namespace s4d::fit
