// Chessboard intrinsics on OpenCV's real 9x6 sample images (left camera, 640x480).
#include "core/calib/intrinsics_calibration.h"

#include <algorithm>
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/base/error.h"
#include "test_support.h"

namespace s4d::calib {
namespace {

namespace fs = std::filesystem;

fs::path boardDir() {
  return test::sharedTestData() / "calib/opencv_stereo_chessboard_9x6";
}

// A folder with copies of the left images only (the folder also holds the right camera).
void copyLeftImages(const fs::path& to, const std::vector<std::string>& skip = {}) {
  for (const auto& e : fs::directory_iterator(boardDir())) {
    const std::string name = e.path().filename().string();
    if (name.rfind("left", 0) != 0 || e.path().extension() != ".jpg") continue;
    if (std::find(skip.begin(), skip.end(), name) != skip.end()) continue;
    fs::copy_file(e.path(), to / name);
  }
}

ChessboardOptions board9x6() {
  ChessboardOptions o;
  o.cornersX = 9;
  o.cornersY = 6;
  o.squareSize = 0.025;
  return o;
}

TEST(IntrinsicsCalibration, RealLeftImagesGivePlausibleCamera) {
  test::TempDir dir("calib_left");
  copyLeftImages(dir.path());
  NullJobContext job;
  const IntrinsicsCalibration c = calibrateFromImageFolder(dir.path(), board9x6(), job);
  ASSERT_EQ(c.views.size(), 13u);
  // The board is visible in all 13 sample images; every one is listed by name, in order.
  int found = 0;
  for (const auto& v : c.views) {
    EXPECT_EQ(v.name.rfind("left", 0), 0u);
    if (!v.corners.empty()) ++found;
    EXPECT_EQ(v.corners.size(), v.corners.empty() ? 0u : 54u) << v.name;
  }
  EXPECT_EQ(found, 13);
  EXPECT_EQ(c.views.front().name, "left01.jpg");
  EXPECT_EQ(c.views.back().name, "left14.jpg");
  EXPECT_GE(c.usedViewCount(), 11);
  EXPECT_EQ(c.camera.width, 640);
  EXPECT_EQ(c.camera.height, 480);
  // A 640x480 webcam-class lens: focal ~ 530 px, principal point near the centre.
  EXPECT_GT(c.camera.fx, 480);
  EXPECT_LT(c.camera.fx, 600);
  EXPECT_NEAR(c.camera.fy / c.camera.fx, 1.0, 0.02);
  EXPECT_NEAR(c.camera.cx, 320, 40);
  EXPECT_NEAR(c.camera.cy, 240, 40);
  EXPECT_GT(c.rmsErrorPx, 0.05);
  EXPECT_LT(c.rmsErrorPx, 0.8);
  EXPECT_EQ(c.camera.dist[4], 0.0);  // k3 fixed by default
  for (const auto& v : c.views) {
    if (v.status != ViewStatus::Used) continue;
    EXPECT_GT(v.rmsErrorPx, 0) << v.name;
    EXPECT_LT(v.rmsErrorPx, 1.5) << v.name;
    EXPECT_GE(v.tiltDeg, 0) << v.name;
    EXPECT_LT(v.tiltDeg, 80) << v.name;
  }
  int cornerSum = 0;
  for (const int n : c.coverage.cornersPerCell) cornerSum += n;
  EXPECT_EQ(cornerSum, 54 * c.usedViewCount());
  EXPECT_EQ(c.coverage.frontalViews + c.coverage.tiltedViews, c.usedViewCount());
  EXPECT_GT(c.coverage.tiltedViews, 0);  // the sample set has tilted boards
  std::printf("left: fx %.2f fy %.2f cx %.2f cy %.2f k1 %.4f rms %.4f px, %d used\n", c.camera.fx,
              c.camera.fy, c.camera.cx, c.camera.cy, c.camera.dist[0], c.rmsErrorPx,
              c.usedViewCount());
}

TEST(IntrinsicsCalibration, StableWhenDroppingOneImage) {
  NullJobContext job;
  test::TempDir all("calib_all");
  copyLeftImages(all.path());
  const IntrinsicsCalibration ref = calibrateFromImageFolder(all.path(), board9x6(), job);
  for (const char* drop : {"left01.jpg", "left06.jpg", "left12.jpg"}) {
    test::TempDir dir("calib_drop");
    copyLeftImages(dir.path(), {drop});
    const IntrinsicsCalibration c = calibrateFromImageFolder(dir.path(), board9x6(), job);
    EXPECT_EQ(c.views.size(), 12u);
    EXPECT_NEAR(c.camera.fx, ref.camera.fx, 0.02 * ref.camera.fx) << drop;
    EXPECT_NEAR(c.camera.fy, ref.camera.fy, 0.02 * ref.camera.fy) << drop;
    EXPECT_NEAR(c.camera.cx, ref.camera.cx, 10) << drop;
    EXPECT_NEAR(c.camera.cy, ref.camera.cy, 10) << drop;
    EXPECT_NEAR(c.rmsErrorPx, ref.rmsErrorPx, 0.15) << drop;
  }
}

TEST(IntrinsicsCalibration, SquareSizeScalesOnlyTheBoardNotTheFocalLength) {
  NullJobContext job;
  test::TempDir dir("calib_sq");
  copyLeftImages(dir.path());
  ChessboardOptions big = board9x6();
  big.squareSize = 0.1;
  const auto a = calibrateFromImageFolder(dir.path(), board9x6(), job);
  const auto b = calibrateFromImageFolder(dir.path(), big, job);
  EXPECT_NEAR(a.camera.fx, b.camera.fx, 1e-3 * a.camera.fx);
  EXPECT_NEAR(a.rmsErrorPx, b.rmsErrorPx, 1e-3);
}

TEST(IntrinsicsCalibration, WrongBoardSizeFindsNoBoardAndRefuses) {
  NullJobContext job;
  test::TempDir dir("calib_wrong");
  copyLeftImages(dir.path());
  ChessboardOptions o = board9x6();
  o.cornersX = 10;
  o.cornersY = 7;  // bigger than the printed board: never found
  try {
    calibrateFromImageFolder(dir.path(), o, job);
    FAIL() << "expected FormatError";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.file(), dir.path().string());
    EXPECT_NE(std::string(e.what()).find("found in 0 of 13"), std::string::npos) << e.what();
  }
}

TEST(IntrinsicsCalibration, UnreadableAndForeignImagesAreListedWithReasons) {
  NullJobContext job;
  test::TempDir dir("calib_bad");
  copyLeftImages(dir.path());
  { std::ofstream(dir / "zz_garbage.jpg") << "this is not a jpeg"; }
  {  // A truncated JPEG: the first 300 bytes of a real one.
    std::ifstream in(boardDir() / "left02.jpg", std::ios::binary);
    std::string head(300, '\0');
    in.read(head.data(), 300);
    std::ofstream(dir / "zz_truncated.jpg", std::ios::binary) << head;
  }
  // A readable image of another size (a COCO photo) is refused by size.
  fs::copy_file(test::sharedTestData() / "coco/000000000785.jpg", dir / "zz_photo.jpg");
  const auto c = calibrateFromImageFolder(dir.path(), board9x6(), job);
  ASSERT_EQ(c.views.size(), 16u);
  EXPECT_EQ(c.views[13].name, "zz_garbage.jpg");
  EXPECT_EQ(c.views[13].status, ViewStatus::Unreadable);
  EXPECT_FALSE(c.views[13].reason.empty());
  EXPECT_EQ(c.views[14].name, "zz_photo.jpg");
  EXPECT_EQ(c.views[14].status, ViewStatus::WrongSize);
  EXPECT_NE(c.views[14].reason.find("640x480"), std::string::npos) << c.views[14].reason;
  EXPECT_EQ(c.views[15].name, "zz_truncated.jpg");
  EXPECT_NE(c.views[15].status, ViewStatus::Used);
  EXPECT_FALSE(c.views[15].reason.empty());
  EXPECT_GE(c.usedViewCount(), 11);
}

TEST(IntrinsicsCalibration, MissingOrEmptyFolderIsAFormatError) {
  NullJobContext job;
  test::TempDir dir("calib_empty");
  EXPECT_THROW(calibrateFromImageFolder(dir / "nope", board9x6(), job), FormatError);
  EXPECT_THROW(calibrateFromImageFolder(dir.path(), board9x6(), job), FormatError);
  // Two boards are not enough.
  fs::copy_file(boardDir() / "left01.jpg", dir / "a.jpg");
  fs::copy_file(boardDir() / "left02.jpg", dir / "b.jpg");
  EXPECT_THROW(calibrateFromImageFolder(dir.path(), board9x6(), job), FormatError);
}

TEST(IntrinsicsCalibration, BadOptionsAreRefused) {
  ChessboardOptions o = board9x6();
  o.squareSize = 0;
  EXPECT_THROW(IntrinsicsCalibrator{o}, InvalidArgument);
  o = board9x6();
  o.cornersX = o.cornersY = 6;
  EXPECT_THROW(IntrinsicsCalibrator{o}, InvalidArgument);
  o = board9x6();
  o.squareSize = std::nan("");
  EXPECT_THROW(IntrinsicsCalibrator{o}, InvalidArgument);
}

TEST(IntrinsicsCalibration, VideoFramesWithStride) {
  test::TempDir dir("calib_video");
  const fs::path video = dir / "board.avi";
  std::vector<cv::Mat> frames;
  for (const char* n : {"left01", "left02", "left03", "left04", "left05", "left06", "left07",
                        "left08", "left09", "left11", "left12", "left13", "left14"})
    frames.push_back(cv::imread((boardDir() / (std::string(n) + ".jpg")).string()));
  {
    cv::VideoWriter w(video.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                      10, cv::Size(640, 480));
    ASSERT_TRUE(w.isOpened());
    // Each board twice: stride 2 sees each once.
    for (const auto& f : frames) {
      w.write(f);
      w.write(f);
    }
  }
  NullJobContext job;
  const auto c = calibrateFromVideo(video, 2, board9x6(), job);
  ASSERT_EQ(c.views.size(), 13u);
  EXPECT_EQ(c.views[0].name, "frame 0");
  EXPECT_EQ(c.views[1].name, "frame 2");
  EXPECT_GE(c.usedViewCount(), 11);
  EXPECT_GT(c.camera.fx, 480);
  EXPECT_LT(c.camera.fx, 600);
  EXPECT_LT(c.rmsErrorPx, 1.0);

  EXPECT_THROW(calibrateFromVideo(dir / "missing.mp4", 1, board9x6(), job), FormatError);
  std::ofstream(dir / "junk.mp4") << "not a video at all";
  EXPECT_THROW(calibrateFromVideo(dir / "junk.mp4", 1, board9x6(), job), FormatError);
  EXPECT_THROW(calibrateFromVideo(video, 0, board9x6(), job), InvalidArgument);
}

TEST(IntrinsicsCalibration, ThinsToMaxViews) {
  test::TempDir dir("calib_thin");
  copyLeftImages(dir.path());
  ChessboardOptions o = board9x6();
  o.maxViews = 5;
  NullJobContext job;
  const auto c = calibrateFromImageFolder(dir.path(), o, job);
  int skipped = 0;
  for (const auto& v : c.views) skipped += v.status == ViewStatus::Skipped;
  EXPECT_EQ(skipped, 8);
  EXPECT_LE(c.usedViewCount(), 5);
}

}  // namespace
}  // namespace s4d::calib

namespace s4d::calib {
namespace {

TEST(IntrinsicsCalibration, AViewFromAnotherLensIsDroppedAsOutlier) {
  // One view stretched 1.3x horizontally (a different aspect ratio than the others' lens): no
  // single camera explains it, so its error stands out and it is dropped with the reason.
  IntrinsicsCalibrator c(board9x6());
  std::vector<cv::Mat> keep;
  for (const char* n : {"left01", "left02", "left03", "left04", "left05", "left06", "left07",
                        "left08", "left09", "left11", "left12", "left13", "left14"}) {
    keep.push_back(
        cv::imread((boardDir() / (std::string(n) + ".jpg")).string(), cv::IMREAD_GRAYSCALE));
    c.addGrayView(n, 640, 480, keep.back().data, keep.back().step[0]);
  }
  // The first sample view whose board stays whole after stretching and cropping.
  cv::Mat stretched;
  for (const cv::Mat& src : keep) {
    cv::Mat wide;
    cv::resize(src, wide, cv::Size(), 1.3, 1.0, cv::INTER_CUBIC);
    cv::Mat crop = wide(cv::Rect((wide.cols - 640) / 2, 0, 640, 480)).clone();
    IntrinsicsCalibrator probe(board9x6());
    if (!probe.addGrayView("probe", 640, 480, crop.data, crop.step[0]).corners.empty()) {
      stretched = crop;
      break;
    }
  }
  ASSERT_FALSE(stretched.empty());
  const ViewReport& odd = c.addGrayView("stretched", 640, 480, stretched.data, stretched.step[0]);
  ASSERT_EQ(odd.corners.size(), 54u);
  NullJobContext job;
  const auto r = c.solve(job);
  ASSERT_EQ(r.views.size(), 14u);
  EXPECT_EQ(r.views.back().status, ViewStatus::OutlierError);
  EXPECT_NE(r.views.back().reason.find("reprojection RMS"), std::string::npos);
  EXPECT_LT(r.rmsErrorPx, 0.8);
  EXPECT_GE(r.usedViewCount(), 11);
}

}  // namespace
}  // namespace s4d::calib
