#pragma once
// Which BVH joint drives each of the 24 SMPL joints. One table per skeleton family seen in
// practice; the family is recognised from the joint names:
//  - "noitom": Noitom Axis / Perception Neuron names (Hips, LeftUpLeg, LeftLeg, LeftFoot,
//    Spine..Spine3, Neck, Head, LeftShoulder = collar, LeftArm, LeftForeArm, LeftHand = wrist),
//    also what the studio's generator writes (SMPL skeleton with these names plus
//    LeftToeBase and LeftHandEnd);
//  - "cmu": the CMU mocap BVH conversions (LHipJoint, LowerBack, Neck1, LFingers, ...);
//  - "mocapbank": Chest/Chest2, LeftCollar, LeftHip, LeftKnee, LeftAnkle, LeftWrist.
// Where a family has no joint for an SMPL joint, an End Site may stand in (toes, hand tips)
// or the SMPL joint stays unmapped (it then turns with its parent).

#include <array>
#include <string>

#include "core/formats/bvh.h"

namespace s4d::mocap {

inline constexpr int kSmplJointCount = 24;
// SMPL joint names in SMPL order (pelvis, left_hip, right_hip, spine1, ...).
extern const std::array<const char*, kSmplJointCount> kSmplJointNames;

struct SmplJointMap {
  std::string family;                           // "noitom", "cmu" or "mocapbank"
  std::array<int, kSmplJointCount> bvhJoint{};  // index into BvhMotion::joints, -1 = unmapped
};

// Picks the family and resolves the table against `motion`. Throws FormatError(source, ...)
// when the skeleton is none of the known families or lacks a joint the body needs (pelvis,
// hips, knees, ankles, shoulders, elbows, wrists, neck or head), naming the joint.
SmplJointMap mapBvhToSmpl(const BvhMotion& motion, const std::string& source);

}  // namespace s4d::mocap
