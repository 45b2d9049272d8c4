#pragma once
// Camera intrinsics from chessboard views (images or video frames): corner detection with
// sub-pixel refinement, OpenCV's calibration, per-view reprojection errors, rejection of bad
// views with a reason, and feedback on what the views cover (image regions and tilts), so
// the annotator knows which views to add. OpenCV stays inside the .cpp files.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/base/job.h"
#include "core/model/camera.h"

namespace s4d::calib {

struct ChessboardOptions {
  int cornersX = 9;           // inner corners along the board's rows
  int cornersY = 6;           // inner corners along the board's columns
  double squareSize = 0.025;  // metres between neighbouring corners
  int subPixelWindow = 5;     // half size of the cornerSubPix search window, pixels
  // Boards are searched on a copy scaled down to at most this width (full-HD frames are
  // slow to search); corners are then refined on the full image.
  int detectionMaxWidth = 1280;
  // A view whose RMS error exceeds max(outlierFactor * median, minOutlierErrorPx) is dropped
  // and the camera solved again without it.
  double outlierFactor = 3.0;
  double minOutlierErrorPx = 1.0;
  int minViews = 3;   // fewer usable views: the calibration is refused
  bool fixK3 = true;  // k3 is poorly observed with few views: keep it at 0
  bool fixTangential = false;
  // At most this many board views enter the solve (spread evenly over the ones found; the
  // rest are reported as skipped): the solve's cost grows with the views.
  int maxViews = 60;
  void check() const;  // throws InvalidArgument naming the bad field
};

enum class ViewStatus { Used, BoardNotFound, OutlierError, Unreadable, WrongSize, Skipped };
const char* viewStatusName(ViewStatus status);

// One chessboard view (an image file or a video frame) and what became of it.
struct ViewReport {
  std::string name;  // file name, or "frame N" for video
  ViewStatus status = ViewStatus::BoardNotFound;
  std::string reason;                    // empty for used views
  std::vector<Eigen::Vector2f> corners;  // detected inner corners, row-major board order
  double rmsErrorPx = -1;                // reprojection RMS of this view (-1: not solved)
  double tiltDeg = -1;                   // angle between board normal and the optical axis
  double tiltDirectionDeg = 0;           // image direction the board leans towards (0 = right)
};

// Coverage of the used views: how many corners fall in each cell of a 3x3 grid over the
// image (row-major, top-left first) and how the board was tilted.
struct CoverageReport {
  std::array<int, 9> cornersPerCell{};
  int frontalViews = 0;                // tilt < 15 degrees
  int tiltedViews = 0;                 // tilt >= 15 degrees
  std::array<int, 4> tiltedTowards{};  // right, down, left, up (image directions)
  std::vector<std::string> hints;      // "no corners in the top-left region", ...
};

struct IntrinsicsCalibration {
  CameraIntrinsics camera;        // width, height, fx, fy, cx, cy, dist (k1 k2 p1 p2 k3)
  double rmsErrorPx = 0;          // over the used views
  std::vector<ViewReport> views;  // every view offered, in order
  CoverageReport coverage;
  int usedViewCount() const;
};

// Collects views, then solves. Views of different sizes than the first are refused.
class IntrinsicsCalibrator {
 public:
  explicit IntrinsicsCalibrator(ChessboardOptions options = {});

  // 8-bit grayscale, row-major with the given stride (bytes per row). Returns the report of
  // the view (the board found or not).
  const ViewReport& addGrayView(const std::string& name, int width, int height,
                                const std::uint8_t* pixels, std::size_t stride);
  // Records a view that could not be read.
  void addFailedView(const std::string& name, ViewStatus status, std::string reason);

  std::size_t viewCount() const { return views_.size(); }
  std::size_t boardCount() const;

  // Throws InvalidArgument when fewer than minViews boards were found.
  IntrinsicsCalibration solve(JobContext& job) const;

 private:
  ChessboardOptions options_;
  int width_ = 0, height_ = 0;
  std::vector<ViewReport> views_;
};

// Every image file (.jpg .jpeg .png .bmp .tif .tiff) of a folder, in name order. Unreadable
// files are listed as such. Throws FormatError when the folder cannot be read or no board is
// found in enough images.
IntrinsicsCalibration calibrateFromImageFolder(const std::filesystem::path& folder,
                                               const ChessboardOptions& options, JobContext& job);
// Every `stride`-th frame of a video (fewer, evenly spread, when that is far more than
// maxViews). Throws FormatError when the video cannot be opened or too few boards.
IntrinsicsCalibration calibrateFromVideo(const std::filesystem::path& video, int stride,
                                         const ChessboardOptions& options, JobContext& job);

}  // namespace s4d::calib
