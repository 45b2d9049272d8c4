#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/base/file_util.h"
#include "core/formats/trajectory_io.h"
#include "format_test_util.h"
#include "test_support.h"

using namespace s4d;

namespace {

Trajectory randomTrajectory(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    TimedPose p;
    p.frameId = i * 2;
    p.time = 1634710215.0 + 0.05 * i;
    p.translation = Eigen::Vector3d(u(rng), u(rng), u(rng));
    p.rotation = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    t.push_back(p);
  }
  return t;
}

// Same rotation (q and -q are the same) within `tol` on every matrix entry.
void expectSameRotation(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double tol) {
  EXPECT_LT((a.toRotationMatrix() - b.toRotationMatrix()).cwiseAbs().maxCoeff(), tol);
}

std::filesystem::path trajData(const std::string& rel) {
  return test::sharedTestData() / "trajectories" / rel;
}

}  // namespace

TEST(SloperTrajectory, WritesTheDocumentedPrintfLayout) {
  test::TempDir dir;
  TimedPose p;
  p.frameId = 3;
  p.translation = Eigen::Vector3d(1.5, -2.25, 0.125);
  p.time = 1634710215.123;
  const auto file = dir / "lidar_trajectory.txt";
  writeSloperTrajectory(file, {p});
  EXPECT_EQ(readFileText(file),
            "3 1.500000 -2.250000 0.125000 0.000000 0.000000 0.000000 1.000000 "
            "1634710215.123\n");
}

TEST(SloperTrajectory, RoundTripIsExactToThePrintedPrecision) {
  test::TempDir dir;
  const Trajectory original = randomTrajectory(200, 7);
  const auto file = dir / "traj.txt";
  writeSloperTrajectory(file, original);
  const Trajectory back = readSloperTrajectory(file);
  ASSERT_EQ(back.size(), original.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].frameId, original[i].frameId);
    EXPECT_NEAR(back[i].time, original[i].time, 5e-4 + 1e-9);
    EXPECT_LT((back[i].translation - original[i].translation).cwiseAbs().maxCoeff(), 5e-7 + 1e-12);
    // Printed quaternion entries are within 5e-7; renormalizing keeps that order.
    EXPECT_LT((back[i].rotation.coeffs() - original[i].rotation.coeffs()).cwiseAbs().maxCoeff(),
              2e-6);
  }
}

TEST(SloperTrajectory, RewritingAFileWithExactUnitQuaternionsGivesTheSameBytes) {
  test::TempDir dir;
  const std::string text =
      "0 1.000000 2.000000 3.000000 0.000000 0.000000 0.000000 1.000000 1634710215.000\n"
      "1 -0.500000 12.345678 -3.000001 0.600000 0.000000 0.000000 0.800000 1634710215.050\n"
      "7 0.000000 0.000000 0.000000 0.000000 0.280000 0.000000 0.960000 1634710215.100\n";
  const auto in = dir / "in.txt";
  const auto out = dir / "out.txt";
  test::writeText(in, text);
  writeSloperTrajectory(out, readSloperTrajectory(in));
  EXPECT_EQ(readFileText(out), text);
}

TEST(SloperTrajectory, ReadsHandWrittenFileWithCommentsCrlfAndUnnormalizedQuaternion) {
  test::TempDir dir;
  const auto file = dir / "t.txt";
  test::writeText(file,
                  "# frame_id x y z qx qy qz qw t\r\n"
                  "\r\n"
                  "0 1.0 2.0 3.0 0 0 0 2 10.000\r\n"
                  "  5\t-1 -2 -3 0 0 0.7071068 0.7071068 10.250\r\n");
  const Trajectory t = readSloperTrajectory(file);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].frameId, 0);
  EXPECT_DOUBLE_EQ(t[0].time, 10.0);
  EXPECT_EQ(t[0].translation, Eigen::Vector3d(1, 2, 3));
  EXPECT_DOUBLE_EQ(t[0].rotation.w(), 1.0);  // (0,0,0,2) normalized
  EXPECT_EQ(t[1].frameId, 5);
  EXPECT_DOUBLE_EQ(t[1].time, 10.25);
  // 90 degrees about z, scalar-last: x axis goes to y.
  EXPECT_LT((t[1].rotation * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-6);
}

TEST(SloperTrajectory, BadLinesNameFileLineAndProblem) {
  test::TempDir dir;
  const auto file = dir / "bad.txt";
  test::writeText(file, "0 0 0 0 0 0 0 1 0\n1 0 0 0 0 0 1 0.5\n");
  test::expectFormatError([&] { readSloperTrajectory(file); }, file,
                          {"line 2", "expected 9 values", "found 8"});
  test::writeText(file, "0 0 0 0 0 0 0 1 0\n1 0 nan 0 0 0 0 1 0.5\n");
  test::expectFormatError([&] { readSloperTrajectory(file); }, file,
                          {"line 2", "column 3", "not finite"});
  test::writeText(file, "0 0 0 0 0 0 0 1 0\n\n1 0 0 x1 0 0 0 1 0.5\n");
  test::expectFormatError([&] { readSloperTrajectory(file); }, file,
                          {"line 3", "column 4", "not a number"});
  test::writeText(file, "0 0 0 0 0 0 0 0 0\n");
  test::expectFormatError([&] { readSloperTrajectory(file); }, file, {"line 1", "zero length"});
  test::writeText(file, "0.5 0 0 0 0 0 0 1 0\n");
  test::expectFormatError([&] { readSloperTrajectory(file); }, file, {"line 1", "frame_id"});
  test::writeText(file, "0 0 0 0 0 0 0 1 inf\n");
  test::expectFormatError([&] { readSloperTrajectory(file); }, file, {"column 9", "not finite"});
}

TEST(SloperTrajectory, MissingFileIsAFormatError) {
  const std::filesystem::path file = "/nonexistent/lidar_trajectory.txt";
  test::expectFormatError([&] { readSloperTrajectory(file); }, file, {"cannot open"});
}

TEST(TumTrajectory, ReadsRealGroundTruthAndEstimate) {
  const auto gt = trajData("tum_fr1_xyz/freiburg1_xyz-groundtruth.txt");
  const Trajectory t = readTumTrajectory(gt);
  ASSERT_EQ(t.size(), 3000u);  // 3003 lines, 3 comments
  // "1305031098.6659 1.3563 0.6305 1.6380 0.6132 0.5962 -0.3311 -0.3986"
  EXPECT_DOUBLE_EQ(t[0].time, 1305031098.6659);
  EXPECT_EQ(t[0].translation, Eigen::Vector3d(1.3563, 0.6305, 1.6380));
  const Eigen::Quaterniond q0 = Eigen::Quaterniond(-0.3986, 0.6132, 0.5962, -0.3311).normalized();
  EXPECT_NEAR(t[0].rotation.w(), q0.w(), 1e-12);
  EXPECT_NEAR(t[0].rotation.x(), q0.x(), 1e-12);
  EXPECT_NEAR(t[0].rotation.norm(), 1.0, 1e-12);
  EXPECT_EQ(t[0].frameId, -1);
  for (std::size_t i = 1; i < t.size(); ++i) ASSERT_GT(t[i].time, t[i - 1].time);

  const Trajectory est = readTumTrajectory(trajData("tum_fr1_xyz/freiburg1_xyz-rgbdslam.txt"));
  ASSERT_EQ(est.size(), 788u);
  EXPECT_DOUBLE_EQ(est[0].time, 1305031102.160407);
  EXPECT_EQ(est[0].translation, Eigen::Vector3d(1.344379, 0.627206, 1.661754));
}

TEST(TumTrajectory, RoundTripIsExactToThePrintedPrecision) {
  test::TempDir dir;
  const Trajectory original = randomTrajectory(100, 11);
  const auto file = dir / "t.tum";
  TrajectoryWriteOptions options;
  options.timeDecimals = 6;
  options.valueDecimals = 9;
  writeTumTrajectory(file, original, options);
  const Trajectory back = readTumTrajectory(file);
  ASSERT_EQ(back.size(), original.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_NEAR(back[i].time, original[i].time, 5e-7);  // %.6f
    EXPECT_LT((back[i].translation - original[i].translation).cwiseAbs().maxCoeff(), 5e-10 + 1e-13);
    EXPECT_LT((back[i].rotation.coeffs() - original[i].rotation.coeffs()).cwiseAbs().maxCoeff(),
              2e-9);
  }
}

TEST(KittiTrajectory, ReadsRealGroundTruthWithIndexOrRateTimes) {
  const auto gtFile = trajData("kitti_00/KITTI_00_gt.txt");
  const Trajectory t = readKittiTrajectory(gtFile);
  ASSERT_EQ(t.size(), 4541u);
  EXPECT_EQ(t[1].frameId, 1);
  EXPECT_DOUBLE_EQ(t[1].time, 1.0);
  // Line 2: "... -4.690294e-02 ... -2.839928e-02 ... 8.586941e-01"
  EXPECT_EQ(t[1].translation, Eigen::Vector3d(-4.690294e-02, -2.839928e-02, 8.586941e-01));
  Eigen::Matrix3d r1;
  r1 << 9.999978e-01, 5.272628e-04, -2.066935e-03, -5.296506e-04, 9.999992e-01, -1.154865e-03,
      2.066324e-03, 1.155958e-03, 9.999971e-01;
  EXPECT_LT((t[1].rotation.toRotationMatrix() - r1).cwiseAbs().maxCoeff(), 5e-6);

  TrajectoryReadOptions rate;
  rate.kittiRateHz = 10.0;
  rate.kittiStartTime = 100.0;
  const Trajectory timed = readKittiTrajectory(trajData("kitti_00/KITTI_00_ORB.txt"), rate);
  ASSERT_EQ(timed.size(), 4541u);
  EXPECT_DOUBLE_EQ(timed[10].time, 101.0);
  EXPECT_NEAR(timed[1].translation.z(), 0.666445315, 1e-15);
}

TEST(KittiTrajectory, RoundTripIsExactToThePrintedPrecision) {
  test::TempDir dir;
  const Trajectory original = randomTrajectory(50, 5);
  const auto file = dir / "poses.txt";
  writeKittiTrajectory(file, original);
  const Trajectory back = readKittiTrajectory(file);
  ASSERT_EQ(back.size(), original.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_LT((back[i].translation - original[i].translation).cwiseAbs().maxCoeff(), 5e-10 + 1e-13);
    expectSameRotation(back[i].rotation, original[i].rotation, 2e-9);
  }
}

TEST(KittiTrajectory, RefusesMatricesThatAreNotRotations) {
  test::TempDir dir;
  const auto file = dir / "k.txt";
  test::writeText(file, "1 0 0 0 0 1 0 0 0 0 1 0\n2 0 0 0 0 1 0 0 0 0 1 0\n");
  test::expectFormatError([&] { readKittiTrajectory(file); }, file, {"line 2", "not a rotation"});
  test::writeText(file, "1 0 0 0 0 1 0 0 0 0 -1 0\n");
  test::expectFormatError([&] { readKittiTrajectory(file); }, file, {"line 1", "reflection"});
  test::writeText(file, "1 0 0 0 0 1 0 0 0 0 1\n");
  test::expectFormatError([&] { readKittiTrajectory(file); }, file, {"line 1", "expected 12"});
}

TEST(CaptureTimePoses, ParsesCaptureTimesAsUtc) {
  double t = 0;
  ASSERT_TRUE(parseCaptureTime("2021-10-26-16-21-29-468", t));
  EXPECT_DOUBLE_EQ(t, 1635265289.468);  // calendar.timegm((2021,10,26,16,21,29)) + 0.468
  ASSERT_TRUE(parseCaptureTime("2000-02-29 00:00:00", t));
  EXPECT_DOUBLE_EQ(t, 951782400.0);
  ASSERT_TRUE(parseCaptureTime("1969-12-31T23:59:59", t));
  EXPECT_DOUBLE_EQ(t, -1.0);
  EXPECT_FALSE(parseCaptureTime("2021-02-29-00-00-00", t));  // not a leap year
  EXPECT_FALSE(parseCaptureTime("2021-13-01-00-00-00", t));
  EXPECT_FALSE(parseCaptureTime("2021-10-26", t));
  EXPECT_FALSE(parseCaptureTime("2021-10-26-16-21-29-", t));
  EXPECT_FALSE(parseCaptureTime("0.999999487", t));
}

TEST(CaptureTimePoses, ReadsTheRealPjlabPoseFile) {
  const auto file =
      test::sharedTestData() / "lidar/pjlab_top_center_seq5/top_center_lidar-pose.txt";
  const Trajectory t = readCaptureTimePoses(file);
  ASSERT_EQ(t.size(), 1081u);  // one pose per line
  EXPECT_DOUBLE_EQ(t[0].time, 1635265289.468);
  // The five PCDs of the folder are the first five lines, 0.1 s apart.
  for (int i = 1; i < 5; ++i) EXPECT_NEAR(t[i].time - t[i - 1].time, 0.1, 1e-6);
  // Line 2: tx ty tz = 0.000086150 -0.000044056 -0.000057432
  EXPECT_EQ(t[1].translation, Eigen::Vector3d(0.000086150, -0.000044056, -0.000057432));
  // Last line: "2021-10-26-16-23-17-529 -0.019386737 -0.999649800 0.018010390 10.927330449 ..."
  const TimedPose& last = t.back();
  EXPECT_DOUBLE_EQ(last.time, 1635265289.0 - 29.0 + 60.0 + 77.529);  // 16:23:17.529
  EXPECT_EQ(last.translation, Eigen::Vector3d(10.927330449, 3.560406871, -0.150632670));
  Eigen::Matrix3d r;
  r << -0.019386737, -0.999649800, 0.018010390, 0.999809898, -0.019420793, -0.001716841,
      0.002066082, 0.017973746, 0.999836679;
  // The file's matrices are orthonormal to ~5e-7; the projection stays that close.
  EXPECT_LT((last.rotation.toRotationMatrix() - r).cwiseAbs().maxCoeff(), 2e-6);
  EXPECT_EQ(last.frameId, 1080);
}

TEST(CaptureTimePoses, BadCaptureTimeNamesLineAndColumn) {
  test::TempDir dir;
  const auto file = dir / "p.txt";
  test::writeText(file,
                  "2021-10-26-16-21-29-468 1 0 0 0 0 1 0 0 0 0 1 0\n"
                  "yesterday 1 0 0 0 0 1 0 0 0 0 1 0\n");
  test::expectFormatError([&] { readCaptureTimePoses(file); }, file,
                          {"line 2", "column 1", "capture time"});
}

TEST(TrajectoryFormatDetection, RecognizesEveryRealFileAndRefusesOthers) {
  EXPECT_EQ(detectTrajectoryFormat(trajData("tum_fr1_xyz/freiburg1_xyz-groundtruth.txt")),
            TrajectoryFormat::Tum);
  EXPECT_EQ(detectTrajectoryFormat(trajData("kitti_00/KITTI_00_gt.txt")), TrajectoryFormat::Kitti);
  EXPECT_EQ(detectTrajectoryFormat(test::sharedTestData() /
                                   "lidar/pjlab_top_center_seq5/top_center_lidar-pose.txt"),
            TrajectoryFormat::CaptureTimePose);
  test::TempDir dir;
  const auto sloper = dir / "lidar_trajectory.txt";
  writeSloperTrajectory(sloper, randomTrajectory(3, 1));
  EXPECT_EQ(detectTrajectoryFormat(sloper), TrajectoryFormat::Sloper4d);
  EXPECT_EQ(readTrajectory(sloper, TrajectoryFormat::Sloper4d).size(), 3u);
  const auto odd = dir / "odd.txt";
  test::writeText(odd, "# only\n1 2 3\n");
  test::expectFormatError([&] { detectTrajectoryFormat(odd); }, odd, {"line 2", "3 columns"});
  test::writeText(odd, "# only a comment\n");
  test::expectFormatError([&] { detectTrajectoryFormat(odd); }, odd, {"no trajectory lines"});
}

TEST(TrajectoryReaders, ADirectoryOrAWrongFormatIsAFormatError) {
  test::TempDir dir;
  EXPECT_THROW(readTumTrajectory(dir.path()), FormatError);
  // A KITTI file read as TUM: 12 columns instead of 8, on the first line.
  test::expectFormatError([&] { readTumTrajectory(trajData("kitti_00/KITTI_00_gt.txt")); },
                          trajData("kitti_00/KITTI_00_gt.txt"),
                          {"line 1", "expected 8", "found 12"});
  test::expectFormatError(
      [&] { readSloperTrajectory(trajData("tum_fr1_xyz/freiburg1_xyz-groundtruth.txt")); },
      trajData("tum_fr1_xyz/freiburg1_xyz-groundtruth.txt"), {"line 4", "expected 9"});
}

TEST(TrajectoryReaders, EveryReaderRefusesADirectoryByName) {
  test::TempDir dir;
  const auto d = dir.path();
  test::expectFormatError([&] { readSloperTrajectory(d); }, d, {"is a directory"});
  test::expectFormatError([&] { readKittiTrajectory(d); }, d, {"is a directory"});
  test::expectFormatError([&] { readCaptureTimePoses(d); }, d, {"is a directory"});
}
