#include "core/detect/hog_person_detector.h"

#include <cmath>

#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "core/base/error.h"
#include "core/detect/box_nms.h"

namespace s4d::detect {

struct HogPersonDetector::Impl {
  cv::HOGDescriptor hog;
  cv::Mat gray, scaled;
};

HogPersonDetector::HogPersonDetector(const HogDetectorOptions& options)
    : options_(options), impl_(std::make_unique<Impl>()) {
  if (!(options.imageScale > 0.05 && options.imageScale <= 8))
    throw InvalidArgument("HOG detector: imageScale must be in (0.05, 8]");
  if (options.windowStride < 1 || options.windowStride > 64)
    throw InvalidArgument("HOG detector: windowStride must be 1..64 pixels");
  if (!(options.scaleStep > 1.001 && options.scaleStep < 2))
    throw InvalidArgument("HOG detector: scaleStep must be in (1.001, 2)");
  if (!(options.nmsIou > 0 && options.nmsIou <= 1))
    throw InvalidArgument("HOG detector: nmsIou must be in (0, 1]");
  if (!std::isfinite(options.scoreThreshold) || !std::isfinite(options.hitThreshold))
    throw InvalidArgument("HOG detector: thresholds must be finite");
  impl_->hog.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
}

HogPersonDetector::~HogPersonDetector() = default;

std::vector<Detection> HogPersonDetector::detect(const ImageRgb8& image) {
  if (image.empty()) return {};
  // OpenCV only wraps the pixels here: no copy of the frame.
  const cv::Mat rgb(image.height, image.width, CV_8UC3,
                    const_cast<std::uint8_t*>(image.pixels.data()));
  cv::cvtColor(rgb, impl_->gray, cv::COLOR_RGB2GRAY);
  const double s = options_.imageScale;
  const cv::Mat* input = &impl_->gray;
  if (s != 1.0) {
    cv::resize(impl_->gray, impl_->scaled, cv::Size(), s, s,
               s < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
    input = &impl_->scaled;
  }
  if (input->cols < 64 || input->rows < 128) return {};

  std::vector<cv::Rect> rects;
  std::vector<double> weights;
  const int stride = options_.windowStride;
  // groupThreshold 0: no OpenCV grouping; our NMS keeps the scores meaningful.
  impl_->hog.detectMultiScale(*input, rects, weights, options_.hitThreshold,
                              cv::Size(stride, stride), cv::Size(0, 0), options_.scaleStep, 0.0,
                              false);
  std::vector<Detection> found;
  found.reserve(rects.size());
  for (std::size_t i = 0; i < rects.size(); ++i) {
    const cv::Rect& r = rects[i];
    double x1 = r.x, y1 = r.y, x2 = r.x + r.width, y2 = r.y + r.height;
    if (options_.tightenBoxes) {
      const double mx = r.width * (12.0 / 64.0), my = r.height * (14.0 / 128.0);
      x1 += mx, x2 -= mx, y1 += my, y2 -= my;
    }
    Detection d;
    d.box = {std::max(0.0, x1 / s), std::max(0.0, y1 / s), std::min<double>(image.width, x2 / s),
             std::min<double>(image.height, y2 / s)};
    d.score = i < weights.size() ? weights[i] : 0.0;  // SVM margin
    found.push_back(d);
  }
  std::vector<Detection> kept =
      suppressNonMaxima(std::move(found), options_.nmsIou, options_.nmsMaxContained);
  std::erase_if(kept, [&](const Detection& d) { return d.score < options_.scoreThreshold; });
  return kept;
}

}  // namespace s4d::detect
