// Feeding chessboard views to the calibrator from an image folder or a video file.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <system_error>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/base/error.h"
#include "core/calib/intrinsics_calibration.h"

namespace s4d::calib {
namespace {

namespace fs = std::filesystem;

bool isImageFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".bmp" || ext == ".tif" ||
         ext == ".tiff";
}

void addMat(IntrinsicsCalibrator& calibrator, const std::string& name, const cv::Mat& image) {
  cv::Mat gray = image;
  if (image.channels() == 3) cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  if (image.channels() == 4) cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  if (gray.depth() != CV_8U || gray.channels() != 1) {
    calibrator.addFailedView(name, ViewStatus::Unreadable, "not an 8-bit image");
    return;
  }
  calibrator.addGrayView(name, gray.cols, gray.rows, gray.data, gray.step[0]);
}

// Runs the solve; a refusal for too few boards is a problem of the input file or folder.
IntrinsicsCalibration solveFor(const IntrinsicsCalibrator& calibrator, const fs::path& source,
                               JobContext& job) {
  try {
    SubJobContext sub(job, 0.8, 1.0);
    return calibrator.solve(sub);
  } catch (const Cancelled&) {
    throw;
  } catch (const InvalidArgument& e) {
    throw FormatError(source.string(), e.what());
  }
}

}  // namespace

IntrinsicsCalibration calibrateFromImageFolder(const fs::path& folder,
                                               const ChessboardOptions& options, JobContext& job) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw FormatError(folder.string(), "not a readable folder of chessboard images");
  std::vector<fs::path> files;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec) && isImageFile(it->path())) files.push_back(it->path());
  if (ec) throw FormatError(folder.string(), "cannot list the folder: " + ec.message());
  if (files.empty()) throw FormatError(folder.string(), "no image files (.jpg, .png, ...)");
  std::sort(files.begin(), files.end());

  IntrinsicsCalibrator calibrator(options);
  for (std::size_t i = 0; i < files.size(); ++i) {
    job.throwIfCancelled();
    job.reportProgress(0.8 * double(i) / double(files.size()), "finding chessboards");
    const std::string name = files[i].filename().string();
    const cv::Mat image = cv::imread(files[i].string(), cv::IMREAD_GRAYSCALE);
    if (image.empty())
      calibrator.addFailedView(name, ViewStatus::Unreadable, "cannot decode the image");
    else
      addMat(calibrator, name, image);
  }
  return solveFor(calibrator, folder, job);
}

IntrinsicsCalibration calibrateFromVideo(const fs::path& video, int stride,
                                         const ChessboardOptions& options, JobContext& job) {
  if (stride < 1) throw InvalidArgument("calibrate from video: stride must be at least 1");
  options.check();
  std::error_code ec;
  if (!fs::is_regular_file(video, ec)) throw FormatError(video.string(), "no such video file");
  cv::VideoCapture capture(video.string(), cv::CAP_FFMPEG);
  if (!capture.isOpened()) throw FormatError(video.string(), "cannot open the video");
  const double total = std::max(1.0, capture.get(cv::CAP_PROP_FRAME_COUNT));
  // Frames to look at: every stride-th; when that is far more than the views wanted, look at
  // evenly spread ones (a few per wanted view, since some miss the board).
  const double candidates = std::ceil(total / stride);
  const double wanted = 3.0 * options.maxViews;
  const int step =
      candidates > wanted ? stride * static_cast<int>(std::ceil(candidates / wanted)) : stride;

  IntrinsicsCalibrator calibrator(options);
  cv::Mat frame;
  for (long long index = 0;; ++index) {
    job.throwIfCancelled();
    if (index % step != 0) {
      if (!capture.grab()) break;
      continue;
    }
    if (!capture.read(frame) || frame.empty()) break;
    job.reportProgress(0.8 * std::min(1.0, double(index) / total), "finding chessboards");
    addMat(calibrator, "frame " + std::to_string(index), frame);
  }
  if (calibrator.viewCount() == 0) throw FormatError(video.string(), "no frame could be decoded");

  return solveFor(calibrator, video, job);
}

}  // namespace s4d::calib
