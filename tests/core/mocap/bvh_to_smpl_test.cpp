// BVH to SMPL on the generator's BVH (true SMPL motion known) and on real BVH files (CMU and
// MocapBank skeletons), plus bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>

#include "core/base/error.h"
#include "core/body/lbs.h"
#include "core/body/procedural_body.h"
#include "core/formats/bvh.h"
#include "core/mocap/bvh_to_smpl.h"
#include "core/npz/npz.h"
#include "core/synth/generator.h"
#include "cached_capture.h"
#include "test_support.h"

namespace s4d::mocap {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

const BodyModel& proceduralModel() {
  static const BodyModel model = makeProceduralBodyModel();
  return model;
}

class GeneratedBvh : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("mocap_synth");
    test::generateCaptureCached(synth::lightSynthOptions(6), dir_->path());
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path mocapFile(const std::string& ext) {
    for (const auto& e : fs::directory_iterator(dir_->path() / "mocap_data"))
      if (e.path().extension() == ext) return e.path();
    return {};
  }
  static test::TempDir* dir_;
};
test::TempDir* GeneratedBvh::dir_ = nullptr;

SmplMotion readTruth(const fs::path& npzPath) {
  NpzReader npz(npzPath);
  const std::vector<double> poses = npz.read("poses").toDoubles();
  const std::vector<double> trans = npz.read("trans").toDoubles();
  const std::vector<double> betas = npz.read("betas").toDoubles();
  SmplMotion m;
  m.poses.resize(trans.size() / 3);
  for (std::size_t i = 0; i < m.poses.size(); ++i) {
    std::copy_n(poses.begin() + 72 * i, 72, m.poses[i].begin());
    m.trans.emplace_back(trans[3 * i], trans[3 * i + 1], trans[3 * i + 2]);
  }
  std::copy_n(betas.begin(), 10, m.betas.begin());
  m.framerate = npz.read("mocap_framerate").valueAt(0);
  return m;
}

// The generator builds its BVH in SMPL joint order and core/formats' writer emits the
// hierarchy depth-first but the frame values in that build order, so the file's columns do
// not follow its own hierarchy (reported; not this module's file). This rebuilds the values
// in hierarchy order from the SMPL order of the joint names, for when the bug is present.
BvhMotion withColumnsInHierarchyOrder(const BvhMotion& file) {
  static const char* kNames[24] = {
      "Hips",        "LeftUpLeg",    "RightUpLeg",    "Spine",     "LeftLeg",     "RightLeg",
      "Spine1",      "LeftFoot",     "RightFoot",     "Spine2",    "LeftToeBase", "RightToeBase",
      "Neck",        "LeftShoulder", "RightShoulder", "Head",      "LeftArm",     "RightArm",
      "LeftForeArm", "RightForeArm", "LeftHand",      "RightHand", "LeftHandEnd", "RightHandEnd"};
  BvhMotion fixed = file;
  for (const BvhJoint& j : file.joints) {
    if (j.endSite) continue;
    const int smpl = int(std::find_if(std::begin(kNames), std::end(kNames),
                                      [&](const char* n) { return j.name == n; }) -
                         std::begin(kNames));
    const int column = smpl == 0 ? 0 : 6 + 3 * (smpl - 1);
    for (int f = 0; f < file.frameCount; ++f)
      for (std::size_t c = 0; c < j.channels.size(); ++c)
        fixed.frame(f)[j.firstChannel + int(c)] = file.frame(f)[column + int(c)];
  }
  return fixed;
}

struct Reproduction {
  double worstJointMetres = 0, worstRotationRad = 0;
};

Reproduction compareWithTruth(const BvhMotion& bvh, const SmplMotion& truth) {
  BvhToSmplOptions o;
  o.model = &proceduralModel();
  o.betas = truth.betas;
  const BvhToSmplResult r = convertBvhToSmpl(bvh, "gen.bvh", o);
  EXPECT_EQ(r.map.family, "noitom");
  EXPECT_EQ(r.motion.size(), truth.size());
  EXPECT_DOUBLE_EQ(r.motion.framerate, truth.framerate);
  LbsOptions lbs;
  lbs.withVertices = false;
  const MotionMeshes got = evaluateMotion(proceduralModel(), r.motion, lbs);
  const MotionMeshes want = evaluateMotion(proceduralModel(), truth, lbs);
  Reproduction out;
  for (std::size_t f = 0; f < truth.size() && f < r.motion.size(); ++f) {
    out.worstJointMetres = std::max(out.worstJointMetres,
                                    (got.joints[f] - want.joints[f]).rowwise().norm().maxCoeff());
    for (int j = 0; j < 24; ++j) {
      const Eigen::Matrix3d a = rodrigues(Vector3d(&r.motion.poses[f][3 * j]));
      const Eigen::Matrix3d b = rodrigues(Vector3d(&truth.poses[f][3 * j]));
      out.worstRotationRad =
          std::max(out.worstRotationRad, Eigen::AngleAxisd(a.transpose() * b).angle());
    }
  }
  return out;
}

TEST_F(GeneratedBvh, ReproducesTheTrueSmplJointsAndFrameRate) {
  const SmplMotion truth = readTruth(mocapFile(".npz"));
  const BvhMotion file = readBvh(mocapFile(".bvh"));
  Reproduction rep = compareWithTruth(file, truth);
  if (rep.worstJointMetres > 0.001) {
    std::cout << "[ note ] generator BVH columns do not follow its hierarchy ("
              << rep.worstJointMetres * 1000 << " mm as read); reordering them\n";
    rep = compareWithTruth(withColumnsInHierarchyOrder(file), truth);
  }
  std::cout << "[ measured ] generator BVH: worst joint error " << rep.worstJointMetres * 1000
            << " mm, worst joint rotation error " << rep.worstRotationRad * 180 / M_PI
            << " deg over " << truth.size() << " frames\n";
  EXPECT_LT(rep.worstJointMetres, 0.001);  // 1 mm (the BVH keeps 6 decimals of cm and degrees)
  EXPECT_LT(rep.worstRotationRad, 1e-3);   // 0.06 deg: every joint, leaves included
}

TEST_F(GeneratedBvh, WritesTheSynthNpzLayout) {
  const BvhMotion bvh = readBvh(mocapFile(".bvh"));
  BvhToSmplResult r = convertBvhToSmpl(bvh, "gen.bvh");
  test::TempDir out("mocap_npz");
  writeSmplMotionNpz(out / "m.npz", r.motion);
  const test::CommandResult py = test::runPython(
      "import numpy as np\n"
      "d = np.load('" +
      (out / "m.npz").string() +
      "')\n"
      "print(sorted(d.files), d['poses'].shape, d['trans'].shape, d['betas'].shape,\n"
      "      d['mocap_framerate'].shape, float(d['mocap_framerate']), d['poses'].dtype)\n");
  ASSERT_EQ(py.exitCode, 0) << py.output;
  EXPECT_NE(py.output.find("['betas', 'mocap_framerate', 'poses', 'trans'] (" +
                           std::to_string(r.motion.size()) + ", 72) (" +
                           std::to_string(r.motion.size()) + ", 3) (10,) () 100.0 float64"),
            std::string::npos)
      << py.output;
}

// Angles between SMPL limbs and the BVH limbs they follow (Z-up world), over all frames.
struct LimbAgreement {
  double medianDeg = 0, p95Deg = 0, maxDeg = 0;
};

LimbAgreement compareLimbs(const BvhMotion& bvh, const BvhToSmplResult& r,
                           const std::vector<std::array<int, 2>>& limbs) {
  LbsOptions lbs;
  lbs.withVertices = false;
  const MotionMeshes smpl = evaluateMotion(proceduralModel(), r.motion, lbs);
  const Eigen::Matrix3d up = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX()).toRotationMatrix();
  std::vector<double> angles;
  BvhPose pose;
  for (int f = 0; f < bvh.frameCount; ++f) {
    computeBvhPose(bvh, f, pose);
    for (const auto& [a, b] : limbs) {
      const Vector3d s = (smpl.joints[f].row(b) - smpl.joints[f].row(a)).transpose();
      const Vector3d m =
          up * (pose.positions[r.map.bvhJoint[b]] - pose.positions[r.map.bvhJoint[a]]);
      angles.push_back(std::acos(std::clamp(s.normalized().dot(m.normalized()), -1.0, 1.0)) * 180 /
                       M_PI);
    }
  }
  std::sort(angles.begin(), angles.end());
  return {angles[angles.size() / 2], angles[angles.size() * 95 / 100], angles.back()};
}

// Thighs, shins, upper arms, forearms, spine to neck, neck to head.
const std::vector<std::array<int, 2>> kLimbs = {{1, 4},   {2, 5},   {4, 7},   {5, 8},  {16, 18},
                                                {17, 19}, {18, 20}, {19, 21}, {9, 12}, {12, 15}};

TEST(RealBvh, CmuSkeletonLimbsFollowTheBvh) {
  const BvhMotion bvh = readBvh(test::sharedTestData() / "bvh" / "cmu_01_01.bvh");
  BvhToSmplOptions o;
  o.unitScale = 0;  // CMU units are not centimetres
  const BvhToSmplResult r = convertBvhToSmpl(bvh, "cmu_01_01.bvh", o);
  EXPECT_EQ(r.map.family, "cmu");
  EXPECT_NEAR(r.motion.framerate, 120.0, 0.01);
  const LimbAgreement a = compareLimbs(bvh, r, kLimbs);
  std::cout << "[ measured ] CMU 01_01: scale " << r.unitScale << " m/unit, limb angle median "
            << a.medianDeg << " p95 " << a.p95Deg << " max " << a.maxDeg << " deg\n";
  EXPECT_LT(a.medianDeg, 1.0);
  EXPECT_LT(a.maxDeg, 5.0);
}

TEST(RealBvh, MocapBankSkeletonLimbsFollowTheBvh) {
  const BvhMotion bvh = readBvh(test::sharedTestData() / "bvh" / "mocapbank_test.bvh");
  const BvhToSmplResult r = convertBvhToSmpl(bvh, "mocapbank_test.bvh");
  EXPECT_EQ(r.map.family, "mocapbank");
  const LimbAgreement a = compareLimbs(bvh, r, kLimbs);
  std::cout << "[ measured ] MocapBank: limb angle median " << a.medianDeg << " p95 " << a.p95Deg
            << " max " << a.maxDeg << " deg\n";
  EXPECT_LT(a.medianDeg, 1.0);
  EXPECT_LT(a.maxDeg, 5.0);
}

TEST(BvhToSmplBadInput, UnknownSkeletonsAndMissingJointsNameTheFile) {
  const std::string text =
      "HIERARCHY\nROOT Body\n{\n OFFSET 0 0 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n"
      " End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.01\n0 0 0\n";
  const BvhMotion odd = parseBvh(text, "odd.bvh");
  try {
    convertBvhToSmpl(odd, "odd.bvh");
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("odd.bvh"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("unknown BVH skeleton"), std::string::npos);
  }
  // A Noitom-named skeleton without its head.
  BvhMotion m;
  using C = BvhChannel;
  const std::vector<C> rot = {C::Zrotation, C::Xrotation, C::Yrotation};
  const int hips = m.addJoint("Hips", -1, {0, 0, 0}, rot);
  const int lu = m.addJoint("LeftUpLeg", hips, {10, 0, 0}, rot);
  m.addJoint("LeftForeArm", lu, {0, -40, 0}, rot);
  m.frameTime = 0.01;
  m.resizeFrames(1);
  try {
    convertBvhToSmpl(m, "headless.bvh");
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("headless.bvh"), std::string::npos) << e.what();
  }
}

TEST(BvhToSmplBadInput, TruncatedAndNonFiniteFilesAreFormatErrors) {
  test::TempDir dir("mocap_bad");
  std::ifstream in(test::sharedTestData() / "bvh" / "mocapbank_test.bvh", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  { std::ofstream(dir / "cut.bvh", std::ios::binary) << bytes.substr(0, bytes.size() / 2); }
  EXPECT_THROW(readBvh(dir / "cut.bvh"), FormatError);
  std::string nan = bytes;
  const auto motion = nan.find("Frame Time");
  const auto line = nan.find('\n', motion) + 1;
  nan.replace(line, 6, "nan   ");
  { std::ofstream(dir / "nan.bvh", std::ios::binary) << nan; }
  try {
    readBvh(dir / "nan.bvh");
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("nan.bvh"), std::string::npos);
  }
  BvhToSmplOptions o;
  o.betas[0] = 1.0;  // betas without a model
  const BvhMotion good = readBvh(test::sharedTestData() / "bvh" / "mocapbank_test.bvh");
  EXPECT_THROW(convertBvhToSmpl(good, "x.bvh", o), InvalidArgument);
}

}  // namespace
}  // namespace s4d::mocap
