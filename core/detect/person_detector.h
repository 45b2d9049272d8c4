#pragma once
// The interface every people detector implements, so better detectors (plugins, networks)
// can replace the built-in HOG one without touching the video runner or the commands.

#include <string>
#include <vector>

#include "core/model/detection.h"
#include "core/model/image.h"

namespace s4d::detect {

class PersonDetector {
 public:
  virtual ~PersonDetector() = default;
  // People boxes in `image` pixels with scores (higher = more confident; the scale is the
  // detector's own). Detection::frame is left 0 and trackId -1: the caller fills them.
  // Must be callable repeatedly; need not be thread-safe (one detector per thread).
  virtual std::vector<Detection> detect(const ImageRgb8& image) = 0;
  // Short name for file names and reports ("hog").
  virtual std::string name() const = 0;
};

}  // namespace s4d::detect
