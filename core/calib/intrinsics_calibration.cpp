#include "core/calib/intrinsics_calibration.h"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/base/error.h"

namespace s4d::calib {
namespace {

constexpr double kTiltedDeg = 15.0;

std::vector<cv::Point3f> boardPoints(const ChessboardOptions& o) {
  std::vector<cv::Point3f> pts;
  pts.reserve(static_cast<std::size_t>(o.cornersX) * o.cornersY);
  for (int y = 0; y < o.cornersY; ++y)
    for (int x = 0; x < o.cornersX; ++x)
      pts.emplace_back(static_cast<float>(x * o.squareSize), static_cast<float>(y * o.squareSize),
                       0.0f);
  return pts;
}

// Finds the board on a scaled-down copy (fast on big frames), refines on the full image.
bool detectCorners(const cv::Mat& gray, const ChessboardOptions& o,
                   std::vector<cv::Point2f>& corners) {
  const cv::Size pattern(o.cornersX, o.cornersY);
  const double scale =
      gray.cols > o.detectionMaxWidth ? double(o.detectionMaxWidth) / gray.cols : 1.0;
  cv::Mat search = gray;
  if (scale < 1.0) cv::resize(gray, search, cv::Size(), scale, scale, cv::INTER_AREA);
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  if (!cv::findChessboardCorners(search, pattern, corners, flags)) return false;
  if (scale < 1.0)
    for (auto& c : corners) c *= static_cast<float>(1.0 / scale);
  const int w = std::max(2, o.subPixelWindow);
  cv::cornerSubPix(gray, corners, cv::Size(w, w), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.01));
  return true;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

void fillCoverage(IntrinsicsCalibration& result) {
  CoverageReport& c = result.coverage;
  const int w = result.camera.width, h = result.camera.height;
  for (const ViewReport& v : result.views) {
    if (v.status != ViewStatus::Used) continue;
    for (const auto& p : v.corners) {
      const int cx = std::clamp(static_cast<int>(3 * p.x() / w), 0, 2);
      const int cy = std::clamp(static_cast<int>(3 * p.y() / h), 0, 2);
      ++c.cornersPerCell[static_cast<std::size_t>(cy * 3 + cx)];
    }
    if (v.tiltDeg < kTiltedDeg) {
      ++c.frontalViews;
    } else {
      ++c.tiltedViews;
      // 0 = right, 90 = down, 180 = left, 270 = up (image axes).
      const double d = std::fmod(v.tiltDirectionDeg + 405.0, 360.0);
      ++c.tiltedTowards[static_cast<std::size_t>(d / 90.0) % 4];
    }
  }
  static const char* kCellNames[9] = {"top-left",    "top",    "top-right",
                                      "left",        "centre", "right",
                                      "bottom-left", "bottom", "bottom-right"};
  for (int i = 0; i < 9; ++i)
    if (c.cornersPerCell[static_cast<std::size_t>(i)] == 0)
      c.hints.push_back(std::string("no corners in the ") + kCellNames[i] +
                        " region: add views with the board there");
  if (c.tiltedViews == 0)
    c.hints.push_back("no tilted views: add views with the board turned 20-45 degrees");
  static const char* kDirNames[4] = {"right", "down", "left", "up"};
  if (c.tiltedViews > 0)
    for (int i = 0; i < 4; ++i)
      if (c.tiltedTowards[static_cast<std::size_t>(i)] == 0)
        c.hints.push_back(std::string("no view with the board leaning ") + kDirNames[i]);
}

}  // namespace

void ChessboardOptions::check() const {
  if (cornersX < 2 || cornersY < 2 || cornersX > 100 || cornersY > 100)
    throw InvalidArgument("chessboard: inner corners must be 2..100 per side, got " +
                          std::to_string(cornersX) + "x" + std::to_string(cornersY));
  if (cornersX == cornersY)
    throw InvalidArgument("chessboard: a square board (" + std::to_string(cornersX) + "x" +
                          std::to_string(cornersY) + ") has no unique orientation");
  if (!(squareSize > 0) || !std::isfinite(squareSize))
    throw InvalidArgument("chessboard: square size must be a positive number of metres");
  if (minViews < 3) throw InvalidArgument("chessboard: minViews must be at least 3");
  if (!(outlierFactor > 1)) throw InvalidArgument("chessboard: outlierFactor must exceed 1");
  if (detectionMaxWidth < 160) throw InvalidArgument("chessboard: detectionMaxWidth < 160");
  if (maxViews < minViews) throw InvalidArgument("chessboard: maxViews < minViews");
}

const char* viewStatusName(ViewStatus status) {
  switch (status) {
    case ViewStatus::Used:
      return "used";
    case ViewStatus::BoardNotFound:
      return "board_not_found";
    case ViewStatus::OutlierError:
      return "outlier_error";
    case ViewStatus::Unreadable:
      return "unreadable";
    case ViewStatus::WrongSize:
      return "wrong_size";
    case ViewStatus::Skipped:
      return "skipped";
  }
  return "unknown";
}

int IntrinsicsCalibration::usedViewCount() const {
  return static_cast<int>(std::count_if(views.begin(), views.end(), [](const ViewReport& v) {
    return v.status == ViewStatus::Used;
  }));
}

IntrinsicsCalibrator::IntrinsicsCalibrator(ChessboardOptions options) : options_(options) {
  options_.check();
}

std::size_t IntrinsicsCalibrator::boardCount() const {
  return static_cast<std::size_t>(std::count_if(views_.begin(), views_.end(), [](const auto& v) {
    return !v.corners.empty() && v.status != ViewStatus::WrongSize;
  }));
}

void IntrinsicsCalibrator::addFailedView(const std::string& name, ViewStatus status,
                                         std::string reason) {
  ViewReport v;
  v.name = name;
  v.status = status;
  v.reason = std::move(reason);
  views_.push_back(std::move(v));
}

const ViewReport& IntrinsicsCalibrator::addGrayView(const std::string& name, int width, int height,
                                                    const std::uint8_t* pixels,
                                                    std::size_t stride) {
  ViewReport v;
  v.name = name;
  if (width <= 0 || height <= 0 || pixels == nullptr || stride < std::size_t(width)) {
    v.status = ViewStatus::Unreadable;
    v.reason = "empty image";
  } else if (width_ != 0 && (width != width_ || height != height_)) {
    v.status = ViewStatus::WrongSize;
    v.reason = "image is " + std::to_string(width) + "x" + std::to_string(height) +
               ", the first view was " + std::to_string(width_) + "x" + std::to_string(height_);
  } else {
    // The calibrator never writes through this header: the cast only satisfies cv::Mat.
    const cv::Mat gray(height, width, CV_8UC1, const_cast<std::uint8_t*>(pixels), stride);
    std::vector<cv::Point2f> corners;
    if (detectCorners(gray, options_, corners)) {
      if (width_ == 0) width_ = width, height_ = height;
      v.status = ViewStatus::Used;
      v.corners.reserve(corners.size());
      for (const auto& c : corners) v.corners.emplace_back(c.x, c.y);
    } else {
      v.status = ViewStatus::BoardNotFound;
      v.reason = "no " + std::to_string(options_.cornersX) + "x" +
                 std::to_string(options_.cornersY) + " chessboard found";
    }
  }
  views_.push_back(std::move(v));
  return views_.back();
}

IntrinsicsCalibration IntrinsicsCalibrator::solve(JobContext& job) const {
  IntrinsicsCalibration result;
  result.views = views_;
  const std::size_t found = boardCount();
  if (found < static_cast<std::size_t>(options_.minViews))
    throw InvalidArgument("calibration needs the board in at least " +
                          std::to_string(options_.minViews) + " views, found in " +
                          std::to_string(found) + " of " + std::to_string(views_.size()));
  if (found > static_cast<std::size_t>(options_.maxViews)) {
    // Keep maxViews boards spread evenly over the ones found.
    std::size_t seen = 0, kept = 0;
    for (ViewReport& v : result.views) {
      if (v.status != ViewStatus::Used) continue;
      const std::size_t wantedUpTo = (seen + 1) * options_.maxViews / found;
      ++seen;
      if (wantedUpTo > kept) {
        ++kept;
        continue;
      }
      v.status = ViewStatus::Skipped;
      v.reason = "more than " + std::to_string(options_.maxViews) + " board views: thinned out";
    }
  }
  const std::vector<cv::Point3f> board = boardPoints(options_);
  int flags = 0;
  if (options_.fixK3) flags |= cv::CALIB_FIX_K3;
  if (options_.fixTangential) flags |= cv::CALIB_ZERO_TANGENT_DIST;
  const cv::Size size(width_, height_);

  // Solve, drop outlier views, solve again until no view is dropped; each round drops at
  // least one view, so this ends (at the latest when too few views remain).
  for (int round = 0;; ++round) {
    job.throwIfCancelled();
    job.reportProgress(1.0 - 0.5 / (round + 1), "calibrating");
    std::vector<std::size_t> used;
    std::vector<std::vector<cv::Point3f>> objectPts;
    std::vector<std::vector<cv::Point2f>> imagePts;
    for (std::size_t i = 0; i < result.views.size(); ++i) {
      const ViewReport& v = result.views[i];
      if (v.status != ViewStatus::Used) continue;
      used.push_back(i);
      objectPts.push_back(board);
      auto& ip = imagePts.emplace_back();
      for (const auto& c : v.corners) ip.emplace_back(c.x(), c.y());
    }
    if (used.size() < static_cast<std::size_t>(options_.minViews))
      throw InvalidArgument("calibration: only " + std::to_string(used.size()) +
                            " views left after dropping outliers; need " +
                            std::to_string(options_.minViews));
    cv::Mat k, dist;
    std::vector<cv::Mat> rvecs, tvecs;
    result.rmsErrorPx =
        cv::calibrateCamera(objectPts, imagePts, size, k, dist, rvecs, tvecs, flags);
    std::vector<double> errors(used.size());
    for (std::size_t j = 0; j < used.size(); ++j) {
      std::vector<cv::Point2f> proj;
      cv::projectPoints(board, rvecs[j], tvecs[j], k, dist, proj);
      double sum = 0;
      for (std::size_t p = 0; p < proj.size(); ++p) {
        const cv::Point2f d = proj[p] - imagePts[j][p];
        sum += d.x * d.x + d.y * d.y;
      }
      errors[j] = std::sqrt(sum / static_cast<double>(proj.size()));
      ViewReport& v = result.views[used[j]];
      v.rmsErrorPx = errors[j];
      cv::Matx33d r;
      cv::Rodrigues(rvecs[j], r);
      const cv::Vec3d n(r(0, 2), r(1, 2), r(2, 2));  // board normal in the camera
      v.tiltDeg = std::acos(std::min(1.0, std::abs(n[2]))) * 180.0 / M_PI;
      // The normal's image-plane part points where the board faces; it leans the other way.
      const double sgn = n[2] < 0 ? 1.0 : -1.0;
      v.tiltDirectionDeg = std::atan2(sgn * n[1], sgn * n[0]) * 180.0 / M_PI;
    }
    const double limit =
        std::max(options_.outlierFactor * median(errors), options_.minOutlierErrorPx);
    bool dropped = false;
    for (std::size_t j = 0; j < used.size(); ++j) {
      if (errors[j] <= limit) continue;
      ViewReport& v = result.views[used[j]];
      v.status = ViewStatus::OutlierError;
      char buf[160];
      std::snprintf(buf, sizeof buf, "reprojection RMS %.3f px above the limit %.3f px", errors[j],
                    limit);
      v.reason = buf;
      dropped = true;
    }
    CameraIntrinsics& cam = result.camera;
    cam.width = width_;
    cam.height = height_;
    cam.fx = k.at<double>(0, 0);
    cam.fy = k.at<double>(1, 1);
    cam.cx = k.at<double>(0, 2);
    cam.cy = k.at<double>(1, 2);
    for (int i = 0; i < 5; ++i)
      cam.dist[static_cast<std::size_t>(i)] = i < dist.cols * dist.rows ? dist.at<double>(i) : 0;
    if (!dropped) break;
  }
  fillCoverage(result);
  job.reportProgress(1.0, "calibrated");
  return result;
}

}  // namespace s4d::calib
