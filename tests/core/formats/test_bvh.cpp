#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/base/job.h"
#include "core/formats/bvh.h"
#include "format_test_util.h"
#include "test_support.h"

using namespace s4d;

namespace {

std::filesystem::path bvhData(const std::string& name) {
  return test::sharedTestData() / "bvh" / name;
}

constexpr double kPi = 3.14159265358979323846;

// An independent forward kinematics in numpy (rotation matrices, token walk), printing
// "name x y z r00 r01 ... r22" of the world transforms for the requested frame.
const char* kPythonFk = R"PY(
import sys
import numpy as np
path, frame = sys.argv[1], int(sys.argv[2])
tok = open(path).read().split()
def rot(axis, deg):
    a = np.radians(deg); c, s = np.cos(a), np.sin(a)
    if axis == 'X': return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == 'Y': return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
joints, stack, i = [], [], 1
while tok[i] != 'MOTION':
    t = tok[i]
    if t in ('ROOT', 'JOINT'):
        joints.append({'name': tok[i + 1], 'parent': stack[-1] if stack else -1,
                       'off': np.zeros(3), 'ch': []}); i += 2
    elif t == 'End':
        joints.append({'name': 'End', 'parent': stack[-1], 'off': np.zeros(3), 'ch': []}); i += 2
    elif t == '{': stack.append(len(joints) - 1); i += 1
    elif t == '}': stack.pop(); i += 1
    elif t == 'OFFSET':
        joints[stack[-1]]['off'] = np.array([float(x) for x in tok[i + 1:i + 4]]); i += 4
    elif t == 'CHANNELS':
        n = int(tok[i + 1]); joints[stack[-1]]['ch'] = tok[i + 2:i + 2 + n]; i += 2 + n
    else: raise SystemExit('bad token ' + t)
nch = sum(len(j['ch']) for j in joints)
start = tok.index('Time:', i) + 2 + frame * nch
vals = [float(x) for x in tok[start:start + nch]]
col = 0
for j in joints:
    t = j['off'].copy(); R = np.eye(3)
    for c in j['ch']:
        v = vals[col]; col += 1
        if c.endswith('position'): t['XYZ'.index(c[0])] = v
        else: R = R @ rot(c[0], v)
    if j['parent'] < 0: j['R'], j['p'] = R, t
    else:
        P = joints[j['parent']]
        j['R'], j['p'] = P['R'] @ R, P['p'] + P['R'] @ t
    if j['name'] != 'End':
        print(j['name'], ' '.join('%.12g' % x for x in list(j['p']) + list(j['R'].ravel())))
)PY";

// Compares every non-end-site joint of `motion` at `frame` with the Python FK.
void expectMatchesPythonFk(const std::filesystem::path& file, const BvhMotion& motion, int frame) {
  if (!test::pythonWithNumpyAvailable()) GTEST_SKIP() << "no /usr/bin/python3 with numpy";
  test::TempDir dir("fk");
  const auto script = dir / "fk.py";
  test::writeText(script, kPythonFk);
  const auto r = test::runCommand("/usr/bin/python3 " + script.string() + " " + file.string() +
                                  " " + std::to_string(frame));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  BvhPose pose;
  computeBvhPose(motion, frame, pose);
  std::istringstream lines(r.output);
  std::string name;
  int checked = 0;
  while (lines >> name) {
    double v[12];
    for (double& x : v) lines >> x;
    const int j = motion.findJoint(name);
    ASSERT_GE(j, 0) << name;
    const Eigen::Vector3d p(v[0], v[1], v[2]);
    EXPECT_LT((pose.positions[j] - p).norm(), 1e-8 * (1 + p.norm())) << name;
    Eigen::Matrix3d rot;
    rot << v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11];
    EXPECT_LT((pose.rotations[j].toRotationMatrix() - rot).cwiseAbs().maxCoeff(), 1e-9) << name;
    ++checked;
  }
  EXPECT_EQ(checked, motion.jointCount());
}

}  // namespace

TEST(BvhReader, ReadsCmuHierarchyAndMotion) {
  const BvhMotion m = readBvh(bvhData("cmu_01_01.bvh"));
  EXPECT_EQ(m.jointCount(), 31);         // ROOT + 30 JOINT
  EXPECT_EQ(m.joints.size(), 31u + 7u);  // + 7 End Sites
  EXPECT_EQ(m.channelCount, 96);
  EXPECT_EQ(m.frameCount, 2752);
  EXPECT_DOUBLE_EQ(m.frameTime, 0.0083333);
  ASSERT_EQ(m.values.size(), 2752u * 96u);
  const BvhJoint& root = m.joints[0];
  EXPECT_EQ(root.name, "Hips");
  EXPECT_EQ(root.parent, -1);
  ASSERT_EQ(root.channels.size(), 6u);
  EXPECT_EQ(root.channels[0], BvhChannel::Xposition);
  EXPECT_EQ(root.channels[3], BvhChannel::Zrotation);
  EXPECT_EQ(root.channels[5], BvhChannel::Xrotation);
  const int leftLeg = m.findJoint("LeftLeg");
  ASSERT_GE(leftLeg, 0);
  EXPECT_EQ(m.joints[leftLeg].offset, Eigen::Vector3d(2.44811, -6.72613, 0.0));
  EXPECT_EQ(m.joints[m.joints[leftLeg].parent].name, "LeftUpLeg");
  EXPECT_EQ(m.joints[leftLeg].firstChannel, 6 + 3 + 3);
  const int toeEnd = m.findJoint("LeftToeBase") + 1;
  EXPECT_TRUE(m.joints[toeEnd].endSite);
  EXPECT_EQ(m.joints[toeEnd].offset, Eigen::Vector3d(0, 0, 1.18966));
  EXPECT_EQ(m.findJoint("End Site"), -1);
  // Frame 0 starts "9.3722 17.8693 -17.3198 0 0 0 0 0 0 -17"; the last frame's last value.
  EXPECT_DOUBLE_EQ(m.frame(0)[0], 9.3722);
  EXPECT_DOUBLE_EQ(m.frame(0)[9], -17.0);
  EXPECT_DOUBLE_EQ(m.frame(1)[3], -3.2316);
}

TEST(BvhReader, ReadsMocapBankFileWithCrlfAndTabs) {
  const BvhMotion m = readBvh(bvhData("mocapbank_test.bvh"));
  EXPECT_EQ(m.jointCount(), 19);
  EXPECT_EQ(m.joints.size(), 19u + 5u);
  EXPECT_EQ(m.channelCount, 60);
  EXPECT_EQ(m.frameCount, 455);
  EXPECT_DOUBLE_EQ(m.frameTime, 0.033333);
  const BvhJoint& root = m.joints[0];
  EXPECT_EQ(root.name, "Hips");  // no '\r' left in names
  EXPECT_EQ(root.channels[4], BvhChannel::Xrotation);
  EXPECT_EQ(m.joints[m.findJoint("Chest2")].offset, Eigen::Vector3d(0.3229, 15.8173, -2.6440));
  EXPECT_DOUBLE_EQ(m.frame(0)[0], -44.0003);
  EXPECT_DOUBLE_EQ(m.frame(0)[59], -6.34);
  EXPECT_DOUBLE_EQ(m.frame(454)[59], -7.44);  // last line "... -7.44 \r\n"
}

TEST(BvhKinematics, CmuFrameZeroMatchesHandComputation) {
  const BvhMotion m = readBvh(bvhData("cmu_01_01.bvh"));
  BvhPose pose;
  computeBvhPose(m, 0, pose);
  // Root: position channels, zero rotation. LHipJoint offset 0 and rotation 0.
  const Eigen::Vector3d hips(9.3722, 17.8693, -17.3198);
  EXPECT_LT((pose.positions[0] - hips).norm(), 1e-12);
  const Eigen::Vector3d upLeg = hips + Eigen::Vector3d(1.36306, -1.79463, 0.83929);
  EXPECT_LT((pose.positions[m.findJoint("LeftUpLeg")] - upLeg).norm(), 1e-12);
  // LeftUpLeg has Zrotation -17 deg: LeftLeg = upLeg + Rz(-17) * (2.44811, -6.72613, 0).
  const double c = std::cos(-17 * kPi / 180), s = std::sin(-17 * kPi / 180);
  const Eigen::Vector3d leg =
      upLeg + Eigen::Vector3d(c * 2.44811 - s * -6.72613, s * 2.44811 + c * -6.72613, 0);
  EXPECT_LT((pose.positions[m.findJoint("LeftLeg")] - leg).norm(), 1e-12);
  EXPECT_NEAR(leg.x(), 11.10987, 1e-4);  // the same sum done by hand
  EXPECT_NEAR(leg.y(), 8.92668, 1e-4);
}

TEST(BvhKinematics, MatchesIndependentNumpyForwardKinematics) {
  const auto cmu = bvhData("cmu_01_01.bvh");
  const BvhMotion m = readBvh(cmu);
  expectMatchesPythonFk(cmu, m, 0);
  expectMatchesPythonFk(cmu, m, 1000);
  const auto bank = bvhData("mocapbank_test.bvh");
  expectMatchesPythonFk(bank, readBvh(bank), 0);
}

TEST(BvhKinematics, ScaleAndAdditivePositionChannels) {
  BvhMotion m;
  const int root =
      m.addJoint("root", -1, Eigen::Vector3d(0, 100, 0),
                 {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition});
  m.addEndSite(root, Eigen::Vector3d(0, 0, 10));
  m.resizeFrames(1);
  m.frame(0)[0] = 1;
  m.frame(0)[1] = 2;
  m.frame(0)[2] = 3;
  BvhPose pose;
  computeBvhPose(m, 0, pose);
  EXPECT_EQ(pose.positions[0], Eigen::Vector3d(1, 2, 3));  // channels replace the offset
  EXPECT_EQ(pose.positions[1], Eigen::Vector3d(1, 2, 13));
  BvhKinematicsOptions add;
  add.positionChannelsAddToOffset = true;
  add.scale = 0.01;
  computeBvhPose(m, 0, pose, add);
  EXPECT_LT((pose.positions[0] - Eigen::Vector3d(0.01, 1.02, 0.03)).norm(), 1e-15);
  EXPECT_THROW(computeBvhPose(m, 1, pose), InvalidArgument);
}

TEST(BvhKinematics, SetLocalRotationInvertsEveryChannelOrder) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const BvhChannel X = BvhChannel::Xrotation, Y = BvhChannel::Yrotation, Z = BvhChannel::Zrotation;
  const std::vector<std::vector<BvhChannel>> orders = {{X, Y, Z}, {X, Z, Y}, {Y, X, Z},
                                                       {Y, Z, X}, {Z, X, Y}, {Z, Y, X}};
  for (const auto& order : orders) {
    BvhJoint joint;
    joint.channels = order;
    std::vector<Eigen::Quaterniond> samples;
    for (int i = 0; i < 50; ++i)
      samples.push_back(Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized());
    // Gimbal lock: the middle axis at +-90 degrees.
    const Eigen::Vector3d mid = Eigen::Vector3d::Unit(channelAxis(order[1]));
    const Eigen::Vector3d first = Eigen::Vector3d::Unit(channelAxis(order[0]));
    samples.push_back(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, first)) *
                      Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, mid)));
    samples.push_back(Eigen::Quaterniond(Eigen::AngleAxisd(-kPi / 2, mid)));
    for (const auto& q : samples) {
      double values[3] = {0, 0, 0};
      setBvhLocalRotation(joint, q, values);
      EXPECT_LE(std::abs(values[1]), 90.0 + 1e-9);
      const Eigen::Quaterniond back = bvhLocalRotation(joint, values);
      EXPECT_LT((back.toRotationMatrix() - q.toRotationMatrix()).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
  BvhJoint two;
  two.channels = {X, Y};
  double v[2];
  EXPECT_THROW(setBvhLocalRotation(two, Eigen::Quaterniond::Identity(), v), InvalidArgument);
}

TEST(BvhWriter, RoundTripOfRealFileKeepsHierarchyAndValues) {
  const BvhMotion original = readBvh(bvhData("mocapbank_test.bvh"));
  test::TempDir dir;
  const auto file = dir / "out.bvh";
  writeBvh(file, original);  // 6 decimals; the file has 2 to 4
  const BvhMotion back = readBvh(file);
  ASSERT_EQ(back.joints.size(), original.joints.size());
  for (std::size_t i = 0; i < back.joints.size(); ++i) {
    EXPECT_EQ(back.joints[i].name, original.joints[i].name);
    EXPECT_EQ(back.joints[i].parent, original.joints[i].parent);
    EXPECT_EQ(back.joints[i].endSite, original.joints[i].endSite);
    EXPECT_EQ(back.joints[i].channels, original.joints[i].channels);
    EXPECT_EQ(back.joints[i].offset, original.joints[i].offset);
  }
  EXPECT_EQ(back.frameCount, original.frameCount);
  EXPECT_DOUBLE_EQ(back.frameTime, original.frameTime);
  EXPECT_EQ(back.values, original.values);  // exact: every value has <= 6 decimals
  // Writing what was read reproduces the bytes.
  EXPECT_EQ(formatBvh(back), readFileText(file));
}

TEST(BvhWriter, BuiltMotionRoundTripsExactlyWithShortestNumbers) {
  BvhMotion m;
  const BvhChannel X = BvhChannel::Xrotation, Y = BvhChannel::Yrotation, Z = BvhChannel::Zrotation;
  const int hips =
      m.addJoint("Hips", -1, Eigen::Vector3d(0, 0.95, 0),
                 {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition, Y, X, Z});
  const int spine = m.addJoint("Spine", hips, Eigen::Vector3d(0, 0.1, 0), {Y, X, Z});
  m.addEndSite(spine, Eigen::Vector3d(0, 0.5, 0));
  const int leg = m.addJoint("Left Up Leg", hips, Eigen::Vector3d(0.1, -0.05, 0), {Z, X, Y});
  m.addEndSite(leg, Eigen::Vector3d(0, -0.9, 0));
  m.frameTime = 1.0 / 30.0;
  m.resizeFrames(4);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-180, 180);
  for (double& v : m.values) v = u(rng);
  BvhWriteOptions exact;
  exact.decimals = -1;
  exact.crlf = true;
  const std::string text = formatBvh(m, exact);
  EXPECT_NE(text.find("JOINT Left Up Leg\r\n"), std::string::npos);
  const BvhMotion back = parseBvh(text, "memory.bvh");
  EXPECT_EQ(back.values, m.values);
  EXPECT_EQ(back.frameTime, m.frameTime);
  EXPECT_EQ(back.joints[3].name, "Left Up Leg");
  EXPECT_EQ(back.joints[3].parent, 0);
  EXPECT_EQ(back.joints[4].parent, 3);
  EXPECT_EQ(back.joints[3].firstChannel, 9);
  m.values.pop_back();
  EXPECT_THROW(formatBvh(m), InvalidArgument);
}

TEST(BvhReader, BadInputNamesFileLineAndProblem) {
  test::TempDir dir;
  const auto file = dir / "bad.bvh";
  const std::string head =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\n  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\n";
  auto check = [&](const std::string& text, std::initializer_list<std::string> parts) {
    test::writeText(file, text);
    test::expectFormatError([&] { readBvh(file); }, file, parts);
  };
  check(head, {"no MOTION"});
  check(head + "MOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3 4 5 6\n1 2 3 4 5\n",
        {"line 15", "5 values", "6 channels"});
  check(head + "MOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3 4 5 6\n1 2 3 4 5 6 7\n",
        {"line 15", "more than 6"});
  check(head + "MOTION\nFrames: 3\nFrame Time: 0.1\n1 2 3 4 5 6\n1 2 3 4 5 6\n",
        {"2 of 3 frames", "truncated"});
  check(head + "MOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3 4 5 6\n1 2 3 4 5 6\n",
        {"line 15", "more frame lines"});
  check(head + "MOTION\nFrames: 1\nFrame Time: 0.1\n1 2 nan 4 5 6\n", {"line 14", "not finite"});
  check(head + "MOTION\nFrames: 1\nFrame Time: 0.1\n1 2 x 4 5 6\n", {"line 14", "'x'"});
  check(head + "MOTION\nFrames: 100000\nFrame Time: 0.1\n1 2 3 4 5 6\n",
        {"Frames", "remain in the file"});
  check(head + "MOTION\nFrames: many\nFrame Time: 0.1\n", {"line 12", "frame count"});
  check(head + "MOTION\nFrames: 1\nFrame Time: 0\n1 2 3 4 5 6\n", {"line 13", "positive"});
  check("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Wrotation Zrotation\n",
        {"line 5", "unknown channel 'Wrotation'"});
  check("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n  CHANNELS 1 Xposition\n}\n",
        {"line 5", "OFFSET value"});
  check("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 1 Xposition\n  JOINT Leg\n  {\n",
        {"truncated"});
  check("HIERARCHY\nROOT Hips\n{\n  CHANNELS 9 Xposition\n", {"line 4", "0..6"});
  check("HIERARCHY\nROOT Hips\n{\n  End Site\n  {\n  CHANNELS 1 Xposition\n",
        {"line 6", "End Site"});
  check("HIERARCHY\nROOT Hips\n{\n  ROTATE 1 2 3\n}\n", {"line 4", "unexpected 'ROTATE'"});
  check("BVH 1.0\n", {"line 1", "starts with HIERARCHY"});
  check("", {"empty file"});
}

TEST(BvhReader, ReportsProgressAndHonoursCancel) {
  struct Recorder : JobContext {
    std::vector<double> fractions;
    void reportProgress(double f, std::string_view) override { fractions.push_back(f); }
    bool isCancelled() const override { return false; }
  } recorder;
  readBvh(bvhData("cmu_01_01.bvh"), &recorder);
  ASSERT_EQ(recorder.fractions.size(), 2752u / 256u);
  EXPECT_NEAR(recorder.fractions.back(), 2560.0 / 2752.0, 1e-12);
  CancellableJobContext job;
  job.cancel();
  EXPECT_THROW(readBvh(bvhData("cmu_01_01.bvh"), &job), Cancelled);
}

TEST(BvhReader, EveryTruncationOfARealFileIsAFormatError) {
  const std::string text = readFileText(bvhData("mocapbank_test.bvh"));
  std::mt19937 rng(17);
  std::uniform_int_distribution<std::size_t> cut(0, text.size() - 4);
  std::vector<std::size_t> cuts = {0, 5, 9, 10, 200, 3000};
  for (int i = 0; i < 60; ++i) cuts.push_back(cut(rng));
  for (std::size_t n : cuts) {
    // Cut inside the last line's final value or before: always detectably short.
    EXPECT_THROW(parseBvh(std::string_view(text).substr(0, n), "cut.bvh"), FormatError) << n;
  }
}

TEST(BvhWriter, WrittenFileGivesTheSameKinematicsInNumpy) {
  BvhMotion m;
  const BvhChannel X = BvhChannel::Xrotation, Y = BvhChannel::Yrotation, Z = BvhChannel::Zrotation;
  const int hips =
      m.addJoint("Hips", -1, Eigen::Vector3d(0, 95, 0),
                 {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition, Y, X, Z});
  const int spine = m.addJoint("Spine", hips, Eigen::Vector3d(0, 10, 1), {X, Y, Z});
  const int head = m.addJoint("Head", spine, Eigen::Vector3d(0, 50, 0), {Z, Y, X});
  m.addEndSite(head, Eigen::Vector3d(0, 20, 0));
  const int leg = m.addJoint("LeftUpLeg", hips, Eigen::Vector3d(10, -5, 0), {Y, Z, X});
  m.addJoint("LeftLeg", leg, Eigen::Vector3d(0, -45, 0), {Z, X, Y});
  m.frameTime = 0.05;
  m.resizeFrames(3);
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int f = 0; f < 3; ++f) {
    double* v = m.frame(f);
    v[0] = 100 * u(rng), v[1] = 90 + u(rng), v[2] = 100 * u(rng);
    for (const BvhJoint& j : m.joints)
      if (!j.endSite)
        setBvhLocalRotation(j, Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized(), v);
  }
  test::TempDir dir;
  const auto file = dir / "built.bvh";
  BvhWriteOptions exact;
  exact.decimals = -1;
  writeBvh(file, m, exact);
  expectMatchesPythonFk(file, m, 2);
}

namespace s4d {
namespace {
// Joints added breadth-first (as the generator adds SMPL's 24): the file is written
// depth-first, and each joint's values must follow it to its column in the file.
TEST(BvhWriter, JointsAddedOutOfHierarchyOrderKeepTheirValues) {
  BvhMotion m;
  const BvhChannel X = BvhChannel::Xrotation, Y = BvhChannel::Yrotation, Z = BvhChannel::Zrotation;
  const int root =
      m.addJoint("Root", -1, Eigen::Vector3d::Zero(),
                 {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition, Z, Y, X});
  const int left = m.addJoint("Left", root, Eigen::Vector3d(1, 0, 0), {Z, Y, X});
  const int right = m.addJoint("Right", root, Eigen::Vector3d(-1, 0, 0), {Z, Y, X});
  const int leftKnee = m.addJoint("LeftKnee", left, Eigen::Vector3d(0, -1, 0), {Z, Y, X});
  m.addEndSite(leftKnee, Eigen::Vector3d(0, -1, 0));
  m.addEndSite(right, Eigen::Vector3d(0, -1, 0));
  m.frameTime = 0.01;
  m.resizeFrames(2);
  for (std::size_t i = 0; i < m.values.size(); ++i) m.values[i] = static_cast<double>(i);
  BvhWriteOptions exact;
  exact.decimals = -1;
  const BvhMotion back = parseBvh(formatBvh(m, exact), "memory.bvh");
  for (const char* name : {"Root", "Left", "Right", "LeftKnee"}) {
    const BvhJoint& a = m.joints[std::size_t(m.findJoint(name))];
    const BvhJoint& b = back.joints[std::size_t(back.findJoint(name))];
    ASSERT_EQ(a.channels.size(), b.channels.size()) << name;
    for (int f = 0; f < 2; ++f)
      for (std::size_t c = 0; c < a.channels.size(); ++c)
        EXPECT_EQ(back.frame(f)[b.firstChannel + c], m.frame(f)[a.firstChannel + c])
            << name << " frame " << f << " channel " << c;
  }
  EXPECT_EQ(back.joints[std::size_t(back.findJoint("LeftKnee"))].parent, back.findJoint("Left"));
}
}  // namespace
}  // namespace s4d
