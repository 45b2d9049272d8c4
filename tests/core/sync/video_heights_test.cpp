// Closed-form cases for the flight apex fit and the lifting of video points to world heights.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/base/error.h"
#include "core/sync/peak_detection.h"
#include "core/sync/stream_peaks.h"
#include "core/sync/video_heights.h"

namespace s4d::sync {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Ballistic flight of 0.5 s (apex lift 0.3066 m) at ta over a ground height of 0.1 m.
double flight(double t, double ta) {
  const double x = std::abs(t - ta);
  return 0.1 + (x < 0.25 ? 4.905 * (0.0625 - x * x) : 0.0);
}

TEST(FlightApex, RecentredWindowFindsTheApexBetweenSamples) {
  std::vector<double> t, v;
  for (int k = 0; k < 60; ++k) {
    t.push_back(10 + k / 20.0);  // 20 Hz
    v.push_back(flight(t.back(), 11.0137));
  }
  // A guess 40 ms off: the first window is lopsided and reaches the ground; the re-centred
  // ones hold the flight only.
  EXPECT_NEAR(refineFlightApex(t, v, 11.05), 11.0137, 1e-6);
  EXPECT_NEAR(refineFlightApex(t, v, 10.98), 11.0137, 1e-6);
  // One iteration from the lopsided window is biased (the ground samples pull it).
  FlightApexOptions once;
  once.iterations = 1;
  once.halfWindow = 0.24;
  EXPECT_GT(std::abs(refineFlightApex(t, v, 11.06, once) - 11.0137), 1e-3);
  // Gaps are skipped; too few samples hand the guess back.
  v[20] = v[21] = kNaN;
  EXPECT_NEAR(refineFlightApex(t, v, 11.02), 11.0137, 1e-6);
  std::vector<double> allGaps(t.size(), kNaN);
  EXPECT_EQ(refineFlightApex(t, allGaps, 11.02), 11.02);
  EXPECT_THROW(refineFlightApex(t, {1.0}, 11.0), InvalidArgument);
  FlightApexOptions bad;
  bad.curvature = 0;
  EXPECT_THROW(refineFlightApex(t, v, 11.0, bad), InvalidArgument);
}

TEST(FlightApex, TracksShareTheApexAtTheirOwnHeights) {
  // Three keypoints of one rigid flight at 30 fps, each at its own height, seen in different
  // frames: the per-frame mean of the ones present would jump by their height differences.
  std::vector<double> t;
  for (int k = 0; k < 60; ++k) t.push_back(20 + k / 30.0);
  const double apex = 20.9871;
  std::vector<std::vector<double>> tracks(3, std::vector<double>(t.size()));
  const double heights[] = {0.0, 0.8, 1.5};
  for (int q = 0; q < 3; ++q)
    for (std::size_t k = 0; k < t.size(); ++k) tracks[q][k] = heights[q] + flight(t[k], apex);
  for (std::size_t k = 0; k < t.size(); k += 3) tracks[2][k] = kNaN;  // head hidden
  for (std::size_t k = 0; k < t.size(); k += 4) tracks[0][k] = kNaN;  // ankle hidden
  FlightApexOptions o;
  o.halfWindow = 0.245;
  EXPECT_NEAR(refineFlightApexTracks(t, tracks, 20.95, o), apex, 1e-6);
  // The mean of the tracks present in each frame is biased by the gaps.
  std::vector<double> mean(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    double sum = 0;
    int n = 0;
    for (const auto& track : tracks)
      if (std::isfinite(track[k])) sum += track[k], ++n;
    mean[k] = sum / n;
  }
  EXPECT_GT(std::abs(refineFlightApex(t, mean, 20.95, o) - apex), 1e-3);
  // Without gaps one track is the single-signal fit.
  std::vector<double> one(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) one[k] = flight(t[k], apex);
  EXPECT_NEAR(refineFlightApexTracks(t, {one}, 20.95, o), refineFlightApex(t, one, 20.95, o),
              1e-12);
  EXPECT_THROW(refineFlightApexTracks(t, {{1.0}}, 20.9, o), InvalidArgument);
  EXPECT_EQ(refineFlightApexTracks(t, {std::vector<double>(t.size(), kNaN)}, 20.9, o), 20.9);
}

TEST(FlightApex, AFrameWithAWrongCameraPoseIsDropped) {
  // Every track of one frame 5.5 cm high (its camera pose interpolated across a step of the
  // scanner), 6 frames before the apex, plus 1 cm noise.
  std::vector<double> t;
  for (int k = 0; k < 60; ++k) t.push_back(k / 30.0);
  const double apex = 0.9977;
  std::vector<std::vector<double>> tracks(4, std::vector<double>(t.size()));
  for (int q = 0; q < 4; ++q)
    for (std::size_t k = 0; k < t.size(); ++k)
      tracks[q][k] = 0.3 * q + flight(t[k], apex) + 0.01 * std::sin(7.3 * k + 1.9 * q);
  for (auto& track : tracks) track[24] += 0.055;
  FlightApexOptions o;
  o.halfWindow = 0.245;
  const double kept = refineFlightApexTracks(t, tracks, 1.0, o);
  o.maxOutliers = 2;
  const double dropped = refineFlightApexTracks(t, tracks, 1.0, o);
  EXPECT_GT(std::abs(kept - apex), 3e-3);
  EXPECT_LT(std::abs(dropped - apex), 1e-3);
  // Without the step nothing is dropped: the same fit as without outlier handling.
  for (auto& track : tracks) track[24] -= 0.055;
  const double clean = refineFlightApexTracks(t, tracks, 1.0, o);
  o.maxOutliers = 0;
  EXPECT_DOUBLE_EQ(clean, refineFlightApexTracks(t, tracks, 1.0, o));
}

TEST(FlightApex, LidarCandidatesTimeAQuantizedFlight) {
  // The lowest point on a 3 cm beam grid (a staircase, the worst case: real returns dither
  // it with range noise and the feet's shape) still times the apex to a few milliseconds.
  std::vector<double> t;
  std::vector<std::vector<Eigen::Vector3f>> pts;
  const double apex = 1.0 + 0.0173;
  for (int k = 0; k < 60; ++k) {
    t.push_back(k / 20.0);
    const double z = 0.03 * std::ceil(flight(t.back(), apex) / 0.03);
    pts.push_back(
        {Eigen::Vector3f(0, 0, z), Eigen::Vector3f(0, 0, z + 1), Eigen::Vector3f(0, 0, 1.7)});
  }
  LidarPeakOptions o;
  const std::vector<PeakCandidate> c = lidarJumpCandidates(t, pts, o);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].time, apex, 0.005);
}

TEST(VideoHeights, UndistortInvertsTheProjection) {
  CameraIntrinsics k;
  k.width = 1920;
  k.height = 1080;
  k.fx = 600;
  k.fy = 599.76;
  k.cx = 971.52;
  k.cy = 535.68;
  k.dist = {-0.06, 0.008, 0.0004, -0.0003, 0.0};
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.3, -0.2, 1), Eigen::Vector3d(-1.1, 0.5, 1)}) {
    const auto px = projectCameraPoint(k, p);
    ASSERT_TRUE(px);
    const Eigen::Vector2d n = undistortPixel(k, *px);
    EXPECT_NEAR(n.x(), p.x(), 1e-9);
    EXPECT_NEAR(n.y(), p.y(), 1e-9);
  }
}

// A camera 6 m from the performer (at the origin), 1.6 m high, bobbing up and down by 4 cm
// and pitching with it (0.7 Hz), looking at the performer along +y.
Eigen::Isometry3d bobbingLidarPose(double t) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  const double w = 2 * M_PI * 0.7;
  p.linear() = Eigen::AngleAxisd(0.005 * std::sin(w * t), Eigen::Vector3d::UnitX()).matrix();
  p.translation() = Eigen::Vector3d(0.3, -6.0, 1.6 + 0.04 * std::sin(w * t + 0.7));
  return p;
}
Eigen::Isometry3d lidarToCamera() {
  Eigen::Matrix3d r;  // LiDAR (x right, y forward, z up) -> OpenCV (x right, y down, z forward)
  r << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.linear() = r;
  return m;
}

// An empty observation set of a 1920 x 1080 camera at 30 fps (fx = fy = 1000, centred).
VideoObservations fullHdObservations() {
  VideoObservations v;
  v.camera.width = 1920;
  v.camera.height = 1080;
  v.camera.fx = v.camera.fy = 1000;
  v.camera.cx = 960;
  v.camera.cy = 540;
  v.camera.fps = 30;
  return v;
}

TEST(VideoHeights, CameraPathInterpolatesAndLiftsHeights) {
  std::vector<double> times;
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < 100; ++i) {
    times.push_back(1000 + i / 20.0);
    poses.push_back(bobbingLidarPose(i / 20.0));
  }
  const CameraPath path(times, poses, lidarToCamera());
  const Eigen::Isometry3d exact = lidarToCamera() * poses[10].inverse();
  EXPECT_TRUE(path.worldToCamera(times[10]).isApprox(exact, 1e-12));
  EXPECT_TRUE(path.worldToCamera(0).isApprox(lidarToCamera() * poses[0].inverse(), 1e-12));
  CameraIntrinsics k;
  k.width = 1920;
  k.height = 1080;
  k.fx = k.fy = 1000;
  k.cx = 960;
  k.cy = 540;
  // The plane through the anchor facing the camera at (0.3, -6): y = 0.05 x.
  const Eigen::Vector3d anchor(0, 0, 0), point(0.1, 0.005, 0.45);
  const Eigen::Isometry3d w2c = path.worldToCamera(times[10]);
  const auto px = projectWorldPoint(k, w2c, point);
  ASSERT_TRUE(px);
  EXPECT_NEAR(liftedHeight(k, w2c, *px, anchor), 0.45, 1e-9);  // a point in the plane
  EXPECT_TRUE(std::isnan(liftedHeight(k, w2c, {960, 540}, Eigen::Vector3d(0.3, -6.0, 0))));
  EXPECT_THROW(CameraPath({0, 0}, {poses[0], poses[1]}, lidarToCamera()), InvalidArgument);
  EXPECT_THROW(CameraPath({0}, {poses[0], poses[1]}, lidarToCamera()), InvalidArgument);
}

TEST(VideoHeights, WorldHeightsTimeTheJumpTheImageRowsDoNot) {
  // The video runs on its own clock: master = (1 + 1e-4) * t_video + 1000.3.
  PiecewiseClock clock;
  clock.segments.push_back({-std::numeric_limits<double>::infinity(), {1000.3, 1e-4}});
  std::vector<double> times;
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < 200; ++i) {
    times.push_back(1000 + i / 20.0);
    poses.push_back(bobbingLidarPose(i / 20.0));
  }
  const CameraPath path(times, poses, lidarToCamera());
  VideoObservations v = fullHdObservations();
  const double apexMaster = 1003.4137;
  const double apexVideo = clock.toStream(apexMaster);
  std::vector<double> rows, videoTimes;
  for (int j = 0; j < 240; ++j) {
    const double tv = j / 30.0, tm = clock.toMaster(tv);
    const Eigen::Isometry3d w2c = path.worldToCamera(tm);
    const double lift = flight(tm, apexMaster) - 0.1;
    CocoSkeleton s{};
    for (int q = 0; q < kCocoJointCount; ++q) {
      // Joints spread over the body in the plane facing the camera, all rising with the lift.
      const double x = 0.02 * q - 0.15;
      const Eigen::Vector3d p(x, 0.05 * x, 0.1 * q + lift);
      const auto px = projectWorldPoint(v.camera, w2c, p);
      s[q] = {px->x(), px->y(), 0.9};
    }
    const auto foot = projectWorldPoint(v.camera, w2c, Eigen::Vector3d(0, 0, lift));
    v.boxes.push_back(Box2d{foot->x() - 80, foot->y() - 350, foot->x() + 80, foot->y()});
    v.keypoints.push_back(s);
    rows.push_back(-foot->y());
    videoTimes.push_back(tv);
  }
  // In image rows the bobbing camera moves the apex by more than 5 ms (the camera path's
  // 20 Hz linear interpolation costs the world heights a fraction of a millisecond).
  FlightApexOptions rowsFit;
  rowsFit.curvature = 9.81 * 1000 / 6.0;  // pixels per metre at 6 m
  EXPECT_GT(std::abs(refineFlightApex(videoTimes, rows, apexVideo, rowsFit) - apexVideo), 0.005);
  // In the world, from keypoints and from the box bottoms alike, well under a millisecond,
  // from a guess 50 ms off.
  const VideoApex fromKeypoints =
      liftedVideoApex(v, path, clock, Eigen::Vector3d::Zero(), apexVideo + 0.05);
  ASSERT_TRUE(fromKeypoints.valid);
  EXPECT_TRUE(fromKeypoints.fromKeypoints);
  EXPECT_NEAR(fromKeypoints.time, apexVideo, 5e-4);
  v.keypoints.clear();
  const VideoApex fromBoxes =
      liftedVideoApex(v, path, clock, Eigen::Vector3d::Zero(), apexVideo - 0.05);
  ASSERT_TRUE(fromBoxes.valid);
  EXPECT_FALSE(fromBoxes.fromKeypoints);
  EXPECT_NEAR(fromBoxes.time, apexVideo, 5e-4);
  // No frames near the guess: invalid.
  EXPECT_FALSE(liftedVideoApex(v, path, clock, Eigen::Vector3d::Zero(), 100.0).valid);
}

// The scanner's head drops 5.5 cm at one instant inside the flight (as the generator's does at
// ~17.6 s); the 20 Hz poses hold it only before and after, so the interpolated camera is up to
// 5.5 cm high in the video frames between. The path flags that interval (a kink of ~5.5 cm
// where a smooth bob gives ~1 mm) and its frames are left out of the apex fit.
TEST(VideoHeights, FramesWhereTheScannerStepsAreGaps) {
  PiecewiseClock clock;
  clock.segments.push_back({-std::numeric_limits<double>::infinity(), {1000.3, 1e-4}});
  const double apexMaster = 1003.4137, stepAt = apexMaster + 0.1 + 0.031;
  const auto trueLidarPose = [&](double tm) {
    Eigen::Isometry3d p = bobbingLidarPose(tm - 1000);
    if (tm > stepAt) p.translation().z() -= 0.055;
    return p;
  };
  std::vector<double> times;
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < 200; ++i) {
    times.push_back(1000 + i / 20.0);
    poses.push_back(trueLidarPose(times.back()));
  }
  const CameraPath path(times, poses, lidarToCamera());
  EXPECT_NEAR(path.poseKinkAt(stepAt), 0.055, 0.003);
  EXPECT_EQ(path.poseKinkAt(stepAt - 0.05), 0.0);  // beside the step: half of it, not kept
  EXPECT_EQ(path.poseKinkAt(stepAt + 0.05), 0.0);
  EXPECT_LT(path.poseKinkAt(1002.02), 0.002);  // the smooth bob
  EXPECT_EQ(path.poseKinkAt(0.0), 0.0);        // outside the poses
  VideoObservations v = fullHdObservations();
  for (int j = 0; j < 240; ++j) {
    const double tm = clock.toMaster(j / 30.0);
    const Eigen::Isometry3d w2c = lidarToCamera() * trueLidarPose(tm).inverse();
    const double lift = flight(tm, apexMaster) - 0.1;
    CocoSkeleton s{};
    for (int q = 0; q < kCocoJointCount; ++q) {
      const double x = 0.02 * q - 0.15;
      const auto px =
          projectWorldPoint(v.camera, w2c, Eigen::Vector3d(x, 0.05 * x, 0.1 * q + lift));
      s[q] = {px->x(), px->y(), 0.9};
    }
    const auto foot = projectWorldPoint(v.camera, w2c, Eigen::Vector3d(0, 0, lift));
    v.boxes.push_back(Box2d{foot->x() - 80, foot->y() - 350, foot->x() + 80, foot->y()});
    v.keypoints.push_back(s);
  }
  const double apexVideo = clock.toStream(apexMaster);
  VideoApexOptions keepAll;
  keepAll.maxPoseKink = 0;
  keepAll.flight.maxOutliers = 0;
  VideoApexOptions dropSteps = keepAll;
  dropSteps.maxPoseKink = 0.01;
  const VideoApex kept =
      liftedVideoApex(v, path, clock, Eigen::Vector3d::Zero(), apexVideo, keepAll);
  const VideoApex dropped =
      liftedVideoApex(v, path, clock, Eigen::Vector3d::Zero(), apexVideo, dropSteps);
  ASSERT_TRUE(kept.valid);
  ASSERT_TRUE(dropped.valid);
  EXPECT_GT(std::abs(kept.time - apexVideo), 1e-3);
  EXPECT_LT(std::abs(dropped.time - apexVideo), 3e-4);
  EXPECT_LT(dropped.samples, kept.samples);
}

TEST(VideoHeights, PerformerKeypointsByOverlap) {
  std::vector<std::optional<Box2d>> boxes{Box2d{0, 0, 10, 20}, std::nullopt, Box2d{5, 5, 15, 25}};
  std::vector<Detection> dets(4);
  dets[0].frame = 0;
  dets[0].box = {1, 0, 10, 20};
  dets[0].hasKeypoints = true;
  dets[0].keypoints[0].x = 7;
  dets[1].frame = 0;
  dets[1].box = {100, 0, 110, 20};  // another person
  dets[1].hasKeypoints = true;
  dets[2].frame = 1;  // no performer box there
  dets[2].box = {0, 0, 10, 20};
  dets[2].hasKeypoints = true;
  dets[3].frame = 2;
  dets[3].box = {5, 5, 15, 25};  // no keypoints
  const auto kp = performerKeypoints(boxes, dets);
  ASSERT_EQ(kp.size(), 3u);
  ASSERT_TRUE(kp[0]);
  EXPECT_EQ((*kp[0])[0].x, 7);
  EXPECT_FALSE(kp[1]);
  EXPECT_FALSE(kp[2]);
}

}  // namespace
}  // namespace s4d::sync
