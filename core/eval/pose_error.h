#pragma once
// Which part of an error pose E an APE/RPE error measures, with evo's definitions
// (evo `--pose_relation`): translation part (m), rotation angle (deg or rad), rotation part
// ||R - I||_F, full transformation ||E - I||_F (both dimensionless).

#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Geometry>

namespace s4d::eval {

enum class PoseRelation { TranslationPart, RotationAngleDeg, RotationAngleRad, RotationPart, Full };

// evo's command-line spellings: "trans_part", "angle_deg", "angle_rad", "rot_part", "full".
std::optional<PoseRelation> parsePoseRelation(std::string_view name);
std::string_view poseRelationName(PoseRelation relation);
// evo's titles: "translation part", "rotation angle in degrees", ...
std::string_view poseRelationTitle(PoseRelation relation);
// "m", "deg", "rad" or "" (dimensionless).
std::string_view poseRelationUnit(PoseRelation relation);

// Rotation angle of R in [0, pi], robust near 0 and pi.
double rotationAngle(const Eigen::Matrix3d& rotation);

// The error of one error pose E (rotation R, translation t).
double poseError(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation,
                 PoseRelation relation);

}  // namespace s4d::eval
