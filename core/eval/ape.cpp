#include "core/eval/ape.h"

#include <string>

#include "core/base/error.h"

namespace s4d::eval {

ApeResult computeApe(const Trajectory& reference, Trajectory estimate, const ApeOptions& options) {
  if (reference.empty() || reference.size() != estimate.size())
    throw InvalidArgument("APE: the reference has " + std::to_string(reference.size()) +
                          " poses and the estimate " + std::to_string(estimate.size()) +
                          "; they must be associated and non-empty");
  ApeResult r;
  r.alignment = alignTrajectory(estimate, reference, options.alignment);
  r.errors.resize(reference.size());
  for (std::size_t i = 0; i < reference.size(); ++i) {
    if (options.relation == PoseRelation::TranslationPart) {
      r.errors[i] = (estimate[i].translation - reference[i].translation).norm();
      continue;
    }
    const Eigen::Isometry3d e = estimate[i].isometry().inverse() * reference[i].isometry();
    r.errors[i] = poseError(e.linear(), e.translation(), options.relation);
  }
  r.statistics = computeStatistics(r.errors);
  return r;
}

}  // namespace s4d::eval
