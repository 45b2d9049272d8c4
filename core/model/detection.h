#pragma once
// 2D person detections and tracks in image pixels.

#include <array>
#include <vector>

namespace s4d {

struct Box2d {
  double x1 = 0, y1 = 0, x2 = 0, y2 = 0;  // top-left and bottom-right corners, pixels
  double width() const { return x2 - x1; }
  double height() const { return y2 - y1; }
  double area() const { return width() > 0 && height() > 0 ? width() * height() : 0.0; }
};

struct Keypoint2d {
  double x = 0, y = 0, confidence = 0;  // COCO visibility or detector confidence
};

inline constexpr int kCocoJointCount = 17;
using CocoSkeleton = std::array<Keypoint2d, kCocoJointCount>;

struct Detection {
  int frame = 0;        // 0-based video frame index
  int trackId = -1;     // -1 when not tracked
  Box2d box;
  double score = 1.0;
  bool hasKeypoints = false;
  CocoSkeleton keypoints{};
};

}  // namespace s4d
