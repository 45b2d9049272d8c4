#pragma once
// Overlap measures between person boxes and skeletons, used for association.

#include "core/model/detection.h"

namespace s4d::track {

// Intersection over union of two corner boxes; 0 when either is empty.
double boxIou(const Box2d& a, const Box2d& b);

// COCO per-joint falloffs (sigmas of the COCO keypoint evaluation, nose..right ankle).
extern const double kCocoKeypointSigmas[kCocoJointCount];

struct OksOptions {
  double minConfidence = 0.1;  // joints below this on either side are ignored
  int minJoints = 3;           // fewer joints seen on both sides -> no OKS (returns -1)
};

// Object keypoint similarity as COCO defines it, exp(-d^2 / (2 s^2 k^2)) averaged over the
// joints seen in both skeletons, with s^2 = `area` (pixels^2) and k = 2 sigma. `shiftX/Y`
// is added to a's joints first (a track's last skeleton moved to its predicted position).
// Returns -1 when fewer than minJoints joints are usable or the area is not positive.
double keypointSimilarity(const CocoSkeleton& a, const CocoSkeleton& b, double area,
                          double shiftX = 0, double shiftY = 0, const OksOptions& options = {});

}  // namespace s4d::track
