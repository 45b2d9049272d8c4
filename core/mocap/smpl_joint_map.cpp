#include "core/mocap/smpl_joint_map.h"

#include <initializer_list>
#include <vector>

#include "core/base/error.h"

namespace s4d::mocap {

const std::array<const char*, kSmplJointCount> kSmplJointNames = {
    "pelvis",     "left_hip",    "right_hip",    "spine1",      "left_knee",     "right_knee",
    "spine2",     "left_ankle",  "right_ankle",  "spine3",      "left_foot",     "right_foot",
    "neck",       "left_collar", "right_collar", "head",        "left_shoulder", "right_shoulder",
    "left_elbow", "right_elbow", "left_wrist",   "right_wrist", "left_hand",     "right_hand"};

namespace {

// Candidates per SMPL joint, first present wins. "X/End" is the End Site under joint X.
using Candidates = std::vector<std::string>;
using Table = std::array<Candidates, kSmplJointCount>;

const Table kNoitom = {
    {{"Hips"},
     {"LeftUpLeg"},
     {"RightUpLeg"},
     {"Spine"},
     {"LeftLeg"},
     {"RightLeg"},
     {"Spine1"},
     {"LeftFoot"},
     {"RightFoot"},
     {"Spine3", "Spine2"},  // Axis Neuron writes Spine..Spine3 or Spine..Spine2
     {"LeftToeBase", "LeftToe", "LeftFoot/End"},
     {"RightToeBase", "RightToe", "RightFoot/End"},
     {"Neck", "Neck1"},
     {"LeftShoulder"},
     {"RightShoulder"},
     {"Head"},
     {"LeftArm"},
     {"RightArm"},
     {"LeftForeArm"},
     {"RightForeArm"},
     {"LeftHand"},
     {"RightHand"},
     {"LeftHandEnd", "LeftHandMiddle1", "LeftInHandMiddle", "LeftHand/End"},
     {"RightHandEnd", "RightHandMiddle1", "RightInHandMiddle", "RightHand/End"}}};

// CMU: LowerBack and Neck sit at zero offset from their parents, the collars
// (LeftShoulder) at zero offset from Spine1, which plays SMPL's spine3.
const Table kCmu = {{{"Hips"},
                     {"LeftUpLeg"},
                     {"RightUpLeg"},
                     {"Spine"},
                     {"LeftLeg"},
                     {"RightLeg"},
                     {},
                     {"LeftFoot"},
                     {"RightFoot"},
                     {"Spine1"},
                     {"LeftToeBase"},
                     {"RightToeBase"},
                     {"Neck1"},
                     {"LeftShoulder"},
                     {"RightShoulder"},
                     {"Head"},
                     {"LeftArm"},
                     {"RightArm"},
                     {"LeftForeArm"},
                     {"RightForeArm"},
                     {"LeftHand"},
                     {"RightHand"},
                     {"LFingers", "LeftFingerBase"},
                     {"RFingers", "RightFingerBase"}}};

const Table kMocapBank = {{{"Hips"},
                           {"LeftHip"},
                           {"RightHip"},
                           {"Chest"},
                           {"LeftKnee"},
                           {"RightKnee"},
                           {},
                           {"LeftAnkle"},
                           {"RightAnkle"},
                           {"Chest2"},
                           {"LeftAnkle/End"},
                           {"RightAnkle/End"},
                           {"Neck"},
                           {"LeftCollar"},
                           {"RightCollar"},
                           {"Head"},
                           {"LeftShoulder"},
                           {"RightShoulder"},
                           {"LeftElbow"},
                           {"RightElbow"},
                           {"LeftWrist"},
                           {"RightWrist"},
                           {"LeftWrist/End"},
                           {"RightWrist/End"}}};

int endSiteOf(const BvhMotion& motion, int parent) {
  for (std::size_t i = 0; i < motion.joints.size(); ++i)
    if (motion.joints[i].endSite && motion.joints[i].parent == parent) return int(i);
  return -1;
}

int resolve(const BvhMotion& motion, const std::string& name) {
  const auto slash = name.find("/End");
  if (slash == std::string::npos) return motion.findJoint(name);
  const int parent = motion.findJoint(name.substr(0, slash));
  return parent < 0 ? -1 : endSiteOf(motion, parent);
}

}  // namespace

SmplJointMap mapBvhToSmpl(const BvhMotion& motion, const std::string& source) {
  SmplJointMap map;
  const Table* table = nullptr;
  if (motion.findJoint("LHipJoint") >= 0 || motion.findJoint("LowerBack") >= 0) {
    map.family = "cmu", table = &kCmu;
  } else if (motion.findJoint("LeftKnee") >= 0 && motion.findJoint("Chest") >= 0) {
    map.family = "mocapbank", table = &kMocapBank;
  } else if (motion.findJoint("LeftUpLeg") >= 0 && motion.findJoint("LeftForeArm") >= 0) {
    map.family = "noitom", table = &kNoitom;
  } else {
    throw FormatError(source,
                      "unknown BVH skeleton: expected Noitom (Hips, LeftUpLeg, LeftForeArm, ...), "
                      "CMU (LHipJoint, LowerBack, ...) or MocapBank (Chest, LeftKnee, ...) joint "
                      "names");
  }
  for (int j = 0; j < kSmplJointCount; ++j) {
    map.bvhJoint[j] = -1;
    for (const std::string& name : (*table)[j]) {
      map.bvhJoint[j] = resolve(motion, name);
      if (map.bvhJoint[j] >= 0) break;
    }
  }
  // Everything but the spine middle, the toes and the hand tips is needed for a body.
  for (const int j : {0, 1, 2, 4, 5, 7, 8, 12, 15, 16, 17, 18, 19, 20, 21}) {
    if (map.bvhJoint[j] < 0) {
      const Candidates& c = (*table)[j];
      throw FormatError(source, std::string("BVH skeleton (") + map.family + ") has no joint '" +
                                    (c.empty() ? "" : c.front()) + "' for SMPL " +
                                    kSmplJointNames[j]);
    }
  }
  if (motion.joints[map.bvhJoint[0]].parent != -1)
    throw FormatError(source, "BVH joint '" + motion.joints[map.bvhJoint[0]].name +
                                  "' (SMPL pelvis) is not the ROOT");
  return map;
}

}  // namespace s4d::mocap
