#pragma once
// SORT-style multi-person tracker over per-frame detections: a constant-velocity Kalman
// filter per track, minimum-cost assignment on box IoU (combined with keypoint similarity
// when both sides have skeletons), gating, birth after minHits consecutive hits and death
// after maxMisses missed frames. Offline: a track's first detections get its ID once it is
// confirmed.

#include <span>
#include <vector>

#include "core/base/job.h"
#include "core/model/detection.h"
#include "core/track/box_kalman.h"
#include "core/track/box_similarity.h"

namespace s4d::track {

struct TrackerOptions {
  // Gate: a track and a detection whose similarity is below this are never associated.
  double minSimilarity = 0.3;
  // Share of the keypoint similarity (OKS) in the combined similarity, used only when the
  // track's last skeleton and the detection's both have enough joints; 0 = boxes only.
  double keypointWeight = 0.5;
  OksOptions oks;
  int minHits = 3;        // consecutive matched frames before a track gets an ID
  int maxMisses = 30;     // frames without a match before a confirmed track ends
  double minScore = 0.0;  // detections scored below are left untracked
  // Confirmed tracks are associated first, so a fresh tentative track cannot steal their
  // detections.
  bool confirmedFirst = true;
  // Output the Kalman-filtered box instead of the detector's box.
  bool outputFilteredBoxes = false;
  int firstTrackId = 1;
  BoxKalmanOptions kalman;
  void check() const;  // throws InvalidArgument
};

struct TrackerResult {
  // The input detections in input order, with trackId set (-1 when never confirmed).
  std::vector<Detection> detections;
  int trackCount = 0;
  int trackedCount = 0;
  int untrackedCount = 0;
};

// Frames may come in any order (they are processed in frame order); input trackIds are
// ignored. Reports progress and checks cancel through `job` when given.
TrackerResult trackDetections(std::span<const Detection> detections,
                              const TrackerOptions& options = {}, JobContext* job = nullptr);

// The similarity used for association, exposed for tests and tools: IoU of the boxes, mixed
// with the OKS of the skeletons (track's shifted by `shiftX/Y`) when both are usable.
double associationSimilarity(const Box2d& predicted, const Detection& detection,
                             const CocoSkeleton* trackSkeleton, double shiftX, double shiftY,
                             const TrackerOptions& options);

}  // namespace s4d::track
