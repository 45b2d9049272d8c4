#pragma once
// Named parts of the SMPL body: joint names and indices, the sensor mount, and the foot
// vertex sets the contact term needs, found from the skinning weights so they work for the
// real SMPL model and the procedural one alike.

#include <array>
#include <string_view>
#include <vector>

#include "core/body/body_model.h"

namespace s4d {

namespace smpl_joint {
inline constexpr int kPelvis = 0, kLeftHip = 1, kRightHip = 2, kSpine1 = 3, kLeftKnee = 4,
                     kRightKnee = 5, kSpine2 = 6, kLeftAnkle = 7, kRightAnkle = 8, kSpine3 = 9,
                     kLeftFoot = 10, kRightFoot = 11, kNeck = 12, kLeftCollar = 13,
                     kRightCollar = 14, kHead = 15, kLeftShoulder = 16, kRightShoulder = 17,
                     kLeftElbow = 18, kRightElbow = 19, kLeftWrist = 20, kRightWrist = 21,
                     kLeftHand = 22, kRightHand = 23;
// The LiDAR sits on the scanning person's head (FORMATS.md).
inline constexpr int kSensorMount = kHead;
}  // namespace smpl_joint

// SMPL's kinematic tree and joint names, in joint order.
inline constexpr std::array<int, 24> kSmplParents = {-1, 0, 0, 0,  1,  2,  3,  4,  5,  6,  7,  8,
                                                     9,  9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21};
inline constexpr std::array<std::string_view, 24> kSmplJointNames = {
    "pelvis",     "left_hip",    "right_hip",    "spine1",      "left_knee",     "right_knee",
    "spine2",     "left_ankle",  "right_ankle",  "spine3",      "left_foot",     "right_foot",
    "neck",       "left_collar", "right_collar", "head",        "left_shoulder", "right_shoulder",
    "left_elbow", "right_elbow", "left_wrist",   "right_wrist", "left_hand",     "right_hand"};
// Index of a joint name, or -1.
int smplJointIndex(std::string_view name);

struct FootVertexOptions {
  double soleHeight = 0.03;   // metres above the lowest foot vertex that count as sole
  double heelFraction = 0.3;  // rear share of the foot length that is heel
  double toeFraction = 0.3;   // front share that is toe
};

// Sole vertices of each foot in the template (Y up, facing +Z), from the vertices whose
// largest skinning weight is that side's ankle or foot joint.
struct FootVertexSets {
  std::vector<int> leftHeel, leftToe, rightHeel, rightToe;
};
FootVertexSets findFootVertices(const BodyModel& model, const FootVertexOptions& options = {});

}  // namespace s4d
