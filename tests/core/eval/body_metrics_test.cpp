// Joint metrics on closed-form cases and the GLAMR import on the real result pickle.

#include <gtest/gtest.h>

#include <sstream>

#include <Eigen/Geometry>

#include "core/base/error.h"
#include "core/eval/glamr_import.h"
#include "core/eval/joint_metrics.h"
#include "test_support.h"

namespace s4d::eval {
namespace {

JointMatrix someJoints() {
  JointMatrix j;
  for (int i = 0; i < 24; ++i) j.row(i) << std::sin(i), 0.1 * i, std::cos(1.7 * i);
  return j;
}

TEST(JointMetrics, ClosedFormCases) {
  const JointMatrix gt = someJoints();
  JointMatrix shifted = gt.rowwise() + Eigen::RowVector3d(0.3, 0.4, 0);
  EXPECT_NEAR(mpjpeFrame(shifted, gt), 0.0, 1e-9);          // root-relative
  EXPECT_NEAR(globalMpjpeFrame(shifted, gt), 500.0, 1e-9);  // 0.5 m -> 500 mm
  // A similarity of the prediction: PA-MPJPE is zero, MPJPE is not.
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.8, Eigen::Vector3d(0, 1, 1).normalized()).matrix();
  const JointMatrix sim = ((1.3 * gt * r.transpose()).rowwise() + Eigen::RowVector3d(1, 2, 3));
  EXPECT_NEAR(paMpjpeFrame(sim, gt), 0.0, 1e-9);
  EXPECT_GT(mpjpeFrame(sim, gt), 10.0);
  // A mirrored prediction cannot be undone by a proper rotation.
  JointMatrix mirrored = gt;
  mirrored.col(0) *= -1;
  EXPECT_GT(paMpjpeFrame(mirrored, gt), 1.0);
  // One joint 10 cm off (not the root): MPJPE = 100 / 24 mm.
  JointMatrix one = gt;
  one(5, 2) += 0.1;
  EXPECT_NEAR(mpjpeFrame(one, gt), 100.0 / 24, 1e-9);
  EXPECT_THROW(mpjpeFrame(gt.topRows(10), gt), InvalidArgument);
}

TEST(JointMetrics, AccelerationErrorOfAKnownCurve) {
  // The prediction's joint 3 follows 0.01 t^2 (accel 0.02 m/frame^2), the truth is static.
  std::vector<JointMatrix> pred(5, someJoints()), gt(5, someJoints());
  for (int t = 0; t < 5; ++t) pred[t](3, 0) += 0.01 * t * t;
  const BodyErrors e = compareJointSequences(pred, gt);
  ASSERT_EQ(e.accel.size(), 3u);
  EXPECT_NEAR(e.meanAccel, 20.0 / 24, 1e-9);
  EXPECT_NEAR(e.mpjpe[0], 0.0, 1e-12);
  EXPECT_NEAR(e.mpjpe[4], 160.0 / 24, 1e-9);
}

TEST(GlamrImport, RealResultMatchesNumpy) {
  const auto path = test::sharedTestData() / "smpl/glamr_running_seed1.pkl";
  const SmplMotion m = readGlamrMotion(path);
  ASSERT_EQ(m.size(), 203u);
  ASSERT_EQ(m.trans.size(), 203u);
  const test::CommandResult r = test::runPython(
      "import pickle, numpy as np\n"
      "d = pickle.load(open('" +
      path.string() +
      "', 'rb'))['person_data'][0]\n"
      "p = np.concatenate([d['smpl_orient_world'], d['smpl_pose']], 1).astype(np.float64)\n"
      "b = d['smpl_beta'].astype(np.float64).mean(0)\n"
      "v = list(p[0, :5]) + list(p[202, 70:72]) + list(d['root_trans_world'][100].astype(float))"
      " + list(b[:2])\n"
      "print(' '.join('%.17g' % x for x in v))\n");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  std::istringstream in(r.output);
  std::vector<double> v;
  for (double x; in >> x;) v.push_back(x);
  ASSERT_EQ(v.size(), 12u) << r.output;
  for (int k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(m.poses[0][k], v[k]);
  EXPECT_DOUBLE_EQ(m.poses[202][70], v[5]);
  EXPECT_DOUBLE_EQ(m.poses[202][71], v[6]);
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(m.trans[100][k], v[7 + k]);
  EXPECT_NEAR(m.betas[0], v[10], 1e-12);  // float32 sums in a different order
  EXPECT_NEAR(m.betas[1], v[11], 1e-12);
}

TEST(GlamrImport, BadFilesAreFormatErrorsNamingTheFile) {
  test::TempDir dir("glamr");
  const auto write = [&](const std::string& name, const std::string& body) {
    const auto p = dir / name;
    const test::CommandResult r =
        test::runPython("import pickle, numpy as np\nd = " + body + "\npickle.dump(d, open('" +
                        p.string() + "', 'wb'), protocol=3)\n");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    return p;
  };
  const auto wrongShape = write("shape.pkl",
                                "{'person_data': {0: {'smpl_pose': np.zeros((4, 60)), "
                                "'smpl_orient_world': np.zeros((4, 3)), 'root_trans_world': "
                                "np.zeros((4, 3)), 'smpl_beta': np.zeros((4, 10))}}}");
  const auto nan = write("nan.pkl",
                         "{'person_data': {0: {'smpl_pose': np.zeros((4, 69)), "
                         "'smpl_orient_world': np.full((4, 3), np.nan), 'root_trans_world': "
                         "np.zeros((4, 3)), 'smpl_beta': np.zeros((4, 10))}}}");
  const auto counts = write("counts.pkl",
                            "{'person_data': {0: {'smpl_pose': np.zeros((4, 69)), "
                            "'smpl_orient_world': np.zeros((3, 3)), 'root_trans_world': "
                            "np.zeros((4, 3)), 'smpl_beta': np.zeros((4, 10))}}}");
  const auto noPerson = write("noperson.pkl", "{'person_data': {1: {}}}");
  for (const auto& p : {wrongShape, nan, counts, noPerson}) {
    try {
      readGlamrMotion(p);
      ADD_FAILURE() << p << " was accepted";
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(p.filename().string()), std::string::npos) << e.what();
    }
  }
  // Truncated real file.
  const auto real = test::sharedTestData() / "smpl/glamr_running_seed1.pkl";
  const auto cut = dir / "cut.pkl";
  std::filesystem::copy_file(real, cut);
  std::filesystem::resize_file(cut, 100000);
  EXPECT_THROW(readGlamrMotion(cut), FormatError);
}

}  // namespace
}  // namespace s4d::eval
