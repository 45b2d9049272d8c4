#pragma once
// People detection with what ships inside OpenCV: the HOG descriptor and its default linear
// SVM for upright pedestrians (Dalal & Triggs, 64 x 128 window). No model files needed.
// Finds standing and walking people at least about 100 pixels tall (after imageScale);
// misses sitting, lying, strongly occluded or very small people.

#include <memory>

#include "core/detect/person_detector.h"

namespace s4d::detect {

struct HogDetectorOptions {
  // The image is resized by this factor before detection: < 1 is faster on big frames
  // (0.5 on 1080p: 4x fewer pixels), > 1 finds people smaller than the 128-pixel window.
  // Boxes are always reported in the original image pixels.
  double imageScale = 1.0;
  int windowStride = 8;     // pixels between windows (multiple of the 8-pixel cell)
  double scaleStep = 1.05;  // pyramid factor between scales
  double hitThreshold = 0;  // SVM margin a window must exceed to be a candidate
  // Boxes whose score (the SVM margin) is below this are dropped after NMS.
  double scoreThreshold = 0.3;
  double nmsIou = 0.4;  // overlap above which the weaker of two boxes is suppressed
  // A box lying this much (share of its area) inside a better one is suppressed too.
  double nmsMaxContained = 0.7;
  // The 64 x 128 window holds the person with a margin (about 16 px top and bottom, 12 px
  // left and right at the window scale); true trims it so boxes hug the person.
  bool tightenBoxes = true;
};

class HogPersonDetector final : public PersonDetector {
 public:
  // Throws InvalidArgument for options out of range.
  explicit HogPersonDetector(const HogDetectorOptions& options = {});
  ~HogPersonDetector() override;
  std::vector<Detection> detect(const ImageRgb8& image) override;
  std::string name() const override { return "hog"; }
  const HogDetectorOptions& options() const { return options_; }

 private:
  struct Impl;
  HogDetectorOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace s4d::detect
