#include "core/eval/trajectory_alignment.h"

#include <algorithm>
#include <string>

#include "core/base/error.h"

namespace s4d::eval {

std::optional<TrajectoryAlignment> parseTrajectoryAlignment(std::string_view name) {
  if (name == "none") return TrajectoryAlignment::None;
  if (name == "se3") return TrajectoryAlignment::Se3;
  if (name == "sim3") return TrajectoryAlignment::Sim3;
  if (name == "origin") return TrajectoryAlignment::Origin;
  if (name == "scale") return TrajectoryAlignment::ScaleOnly;
  return std::nullopt;
}

std::string_view trajectoryAlignmentName(TrajectoryAlignment alignment) {
  switch (alignment) {
    case TrajectoryAlignment::None:
      return "none";
    case TrajectoryAlignment::Se3:
      return "se3";
    case TrajectoryAlignment::Sim3:
      return "sim3";
    case TrajectoryAlignment::Origin:
      return "origin";
    case TrajectoryAlignment::ScaleOnly:
      return "scale";
  }
  return "";
}

void applySimilarity(Trajectory& trajectory, const Similarity3& transform) {
  const Eigen::Quaterniond q(transform.rotation);
  for (TimedPose& pose : trajectory) {
    pose.translation = transform.apply(pose.translation);
    pose.rotation = (q * pose.rotation).normalized();
  }
}

namespace {

PointRows positionsOf(const Trajectory& trajectory, std::size_t count) {
  PointRows p(static_cast<Eigen::Index>(count), 3);
  for (std::size_t i = 0; i < count; ++i)
    p.row(static_cast<Eigen::Index>(i)) = trajectory[i].translation.transpose();
  return p;
}

}  // namespace

Similarity3 alignTrajectory(Trajectory& estimate, const Trajectory& reference,
                            const AlignmentOptions& options) {
  if (options.mode == TrajectoryAlignment::None) return {};
  if (estimate.empty() || estimate.size() != reference.size())
    throw InvalidArgument("trajectory alignment: the estimate has " +
                          std::to_string(estimate.size()) + " poses, the reference " +
                          std::to_string(reference.size()) + " (associate them first)");
  Similarity3 t;
  if (options.mode == TrajectoryAlignment::Origin) {
    const Eigen::Isometry3d toOrigin = reference[0].isometry() * estimate[0].isometry().inverse();
    t.rotation = toOrigin.linear();
    t.translation = toOrigin.translation();
  } else {
    std::size_t n = estimate.size();
    if (options.alignFrames >= 0) n = std::min(n, static_cast<std::size_t>(options.alignFrames));
    const bool withScale = options.mode != TrajectoryAlignment::Se3;
    const Similarity3 u =
        umeyamaAlignment(positionsOf(estimate, n), positionsOf(reference, n), withScale);
    if (options.mode == TrajectoryAlignment::ScaleOnly) {
      t.scale = u.scale;
    } else {
      t = u;
    }
  }
  applySimilarity(estimate, t);
  return t;
}

}  // namespace s4d::eval
