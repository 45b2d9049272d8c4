// Calibration figures: chessboard search on a 640x480 sample view and on the same view
// upscaled to full HD, the full 13-view calibration, a 12-pair PnP solve, and the ground
// plane of the real hdl_localization map (101k points).
#include <random>

#include <benchmark/benchmark.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/calib/intrinsics_calibration.h"
#include "core/calib/pnp_solver.h"
#include "core/pointcloud/pcd.h"
#include "core/points/ground_plane.h"
#include "test_support.h"

namespace {

using namespace s4d;

std::filesystem::path boards() {
  return test::sharedTestData() / "calib/opencv_stereo_chessboard_9x6";
}

void detectView(benchmark::State& state, int width) {
  cv::Mat gray = cv::imread((boards() / "left03.jpg").string(), cv::IMREAD_GRAYSCALE);
  if (width != gray.cols)
    cv::resize(gray, gray, cv::Size(width, width * 3 / 4), 0, 0, cv::INTER_CUBIC);
  for (auto _ : state) {
    calib::IntrinsicsCalibrator c;
    const auto& v = c.addGrayView("v", gray.cols, gray.rows, gray.data, gray.step[0]);
    if (v.corners.empty()) state.SkipWithError("board not found");
  }
}
void BM_DetectChessboard640(benchmark::State& s) {
  detectView(s, 640);
}
void BM_DetectChessboard1920(benchmark::State& s) {
  detectView(s, 1920);
}
BENCHMARK(BM_DetectChessboard640)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DetectChessboard1920)->Unit(benchmark::kMillisecond);

void BM_CalibrateThirteenViews(benchmark::State& state) {
  calib::IntrinsicsCalibrator c;
  std::vector<cv::Mat> keep;
  for (const auto& e : std::filesystem::directory_iterator(boards()))
    if (e.path().filename().string().rfind("left", 0) == 0) {
      keep.push_back(cv::imread(e.path().string(), cv::IMREAD_GRAYSCALE));
      c.addGrayView(e.path().filename().string(), keep.back().cols, keep.back().rows,
                    keep.back().data, keep.back().step[0]);
    }
  NullJobContext job;
  for (auto _ : state) benchmark::DoNotOptimize(c.solve(job).rmsErrorPx);
}
BENCHMARK(BM_CalibrateThirteenViews)->Unit(benchmark::kMillisecond);

void BM_PnpTwelvePairs(benchmark::State& state) {
  CameraIntrinsics k;
  k.width = 1920, k.height = 1080, k.fx = 600, k.fy = 600, k.cx = 960, k.cy = 540;
  k.dist = {-0.06, 0.008, 0.0004, -0.0003, 0.0};
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(0.2, -0.1, 1.0);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1), d(3, 20);
  std::normal_distribution<double> n(0, 1);
  std::vector<calib::Correspondence> pairs;
  while (pairs.size() < 12) {
    const double z = d(rng);
    const Eigen::Vector3d pc(u(rng) * z, 0.5 * u(rng) * z, z);
    const auto px = projectCameraPoint(k, pc);
    if (!px || px->x() < 0 || px->x() > 1920 || px->y() < 0 || px->y() > 1080) continue;
    pairs.push_back({*px + Eigen::Vector2d(n(rng), n(rng)), pose.inverse() * pc});
  }
  for (auto _ : state)
    benchmark::DoNotOptimize(
        calib::solveLidarToCamera(pairs, k, Eigen::Isometry3d::Identity()).inlierRmsPx);
}
BENCHMARK(BM_PnpTwelvePairs)->Unit(benchmark::kMicrosecond);

void BM_GroundPlaneRealMap(benchmark::State& state) {
  const auto map = readPcd(test::sharedTestData() / "lidar/map/hdl_localization_map2.pcd");
  points::GroundPlaneOptions o;
  o.distanceThreshold = 0.1;
  NullJobContext job;
  for (auto _ : state) benchmark::DoNotOptimize(points::fitGroundPlane(map.cloud, o, job).height);
  state.counters["points"] = static_cast<double>(map.cloud.size());
}
BENCHMARK(BM_GroundPlaneRealMap)->Unit(benchmark::kMillisecond);

}  // namespace
