#pragma once
// The 2D drawing of one video frame's overlays, in image pixels: boxes with track IDs, line
// segments (skeleton bones, mesh wireframe), filled triangles (mesh) and coloured points
// (LiDAR returns). Plain data, so the GUI painter and the video export share the maths.

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/model/detection.h"

namespace s4d::overlay {

struct Rgb {
  std::uint8_t r = 255, g = 255, b = 255;
  bool operator==(const Rgb&) const = default;
};

struct BoxItem {
  Box2d box;
  int trackId = -1;  // -1: an untracked detection
  bool performer = false;
  double score = 1.0;
  Rgb colour;
};

struct Segment2d {
  Eigen::Vector2f a, b;
  Rgb colour;
};

struct Triangle2d {
  Eigen::Vector2f p[3];
  Rgb colour;
};

struct ColouredPoint {
  Eigen::Vector2f pixel;
  Rgb colour;
};

// Which layers to compute (each is toggled in the video pane).
struct OverlayLayers {
  bool boxes = true;
  bool skeletons = true;
  bool lidarPoints = false;
  bool mesh = false;
  bool meshFilled = false;  // filled triangles instead of the wireframe
  bool performerPoints = false;
};

struct FrameOverlay {
  int videoFrame = -1;
  int lidarFrame = -1;  // the LiDAR frame whose points, pose and mesh are drawn
  std::vector<BoxItem> boxes;
  std::vector<Segment2d> skeletonBones;
  std::vector<ColouredPoint> keypoints;
  std::vector<Segment2d> meshEdges;
  std::vector<Triangle2d> meshTriangles;  // back to front
  std::vector<ColouredPoint> lidarPoints;
  std::vector<ColouredPoint> performerPoints;
};

// A stable, well separated colour per track ID (golden-ratio hue steps).
Rgb trackColour(int trackId);

// The 19 links of the COCO person category's skeleton (0-based joint indices).
const std::vector<std::array<int, 2>>& cocoBones();

}  // namespace s4d::overlay
