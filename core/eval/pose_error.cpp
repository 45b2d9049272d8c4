#include "core/eval/pose_error.h"

#include <cmath>
#include <numbers>

namespace s4d::eval {

std::optional<PoseRelation> parsePoseRelation(std::string_view name) {
  if (name == "trans_part") return PoseRelation::TranslationPart;
  if (name == "angle_deg") return PoseRelation::RotationAngleDeg;
  if (name == "angle_rad") return PoseRelation::RotationAngleRad;
  if (name == "rot_part") return PoseRelation::RotationPart;
  if (name == "full") return PoseRelation::Full;
  return std::nullopt;
}

std::string_view poseRelationName(PoseRelation relation) {
  switch (relation) {
    case PoseRelation::TranslationPart:
      return "trans_part";
    case PoseRelation::RotationAngleDeg:
      return "angle_deg";
    case PoseRelation::RotationAngleRad:
      return "angle_rad";
    case PoseRelation::RotationPart:
      return "rot_part";
    case PoseRelation::Full:
      return "full";
  }
  return "";
}

std::string_view poseRelationTitle(PoseRelation relation) {
  switch (relation) {
    case PoseRelation::TranslationPart:
      return "translation part";
    case PoseRelation::RotationAngleDeg:
      return "rotation angle in degrees";
    case PoseRelation::RotationAngleRad:
      return "rotation angle in radians";
    case PoseRelation::RotationPart:
      return "rotation part";
    case PoseRelation::Full:
      return "full transformation";
  }
  return "";
}

std::string_view poseRelationUnit(PoseRelation relation) {
  switch (relation) {
    case PoseRelation::TranslationPart:
      return "m";
    case PoseRelation::RotationAngleDeg:
      return "deg";
    case PoseRelation::RotationAngleRad:
      return "rad";
    default:
      return "";
  }
}

double rotationAngle(const Eigen::Matrix3d& rotation) {
  // atan2(|sin|, cos) keeps precision where acos((trace - 1) / 2) loses it (small angles).
  const double c = 0.5 * (rotation.trace() - 1.0);
  const Eigen::Vector3d axis(rotation(2, 1) - rotation(1, 2), rotation(0, 2) - rotation(2, 0),
                             rotation(1, 0) - rotation(0, 1));
  return std::atan2(0.5 * axis.norm(), c);
}

double poseError(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation,
                 PoseRelation relation) {
  switch (relation) {
    case PoseRelation::TranslationPart:
      return translation.norm();
    case PoseRelation::RotationAngleRad:
      return rotationAngle(rotation);
    case PoseRelation::RotationAngleDeg:
      return rotationAngle(rotation) * 180.0 / std::numbers::pi;
    case PoseRelation::RotationPart:
      return (rotation - Eigen::Matrix3d::Identity()).norm();
    case PoseRelation::Full: {
      // ||E - I_4||_F: the bottom row of E - I is zero.
      return std::sqrt((rotation - Eigen::Matrix3d::Identity()).squaredNorm() +
                       translation.squaredNorm());
    }
  }
  return 0;
}

}  // namespace s4d::eval
