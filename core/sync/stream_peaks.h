#pragma once
// Jump suggestions in the LiDAR and video streams, scored, for the annotator to confirm.
//  - LiDAR: the lowest performer point per frame (the feet) rises and falls as a ballistic
//    flight; the apex comes from a parabola of known curvature (g) through the flight.
//  - Video: the bottom of the performer's box (feet) in body heights (pixels / median box
//    height), the top when the bottom touches the image border.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/model/detection.h"

namespace s4d::sync {

struct PeakCandidate {
  double time = 0;        // apex, seconds on the stream's clock
  double prominence = 0;  // metres (LiDAR) or body heights (video)
  double score = 0;       // 0..1: prominence and sample coverage of the flight
};

struct LidarPeakOptions {
  double minProminence = 0.22;  // metres
  int minPoints = 3;            // fewer performer points: the frame is a gap
  double halfWindow = 0.16;     // seconds of frames in the peak's first apex fit
  double gravity = 9.81;
  // Then the apex from the frames within this many seconds of it, the window re-centred
  // (refineFlightApex): the whole flight, symmetric about the apex. 0 = off.
  double flightHalfWindow = 0.22;
  double footBand = 0.10;  // metres, see lidarFootSignal
};
// The signals the suggestions are found in (NaN where a frame has no data): the lowest
// performer point per LiDAR frame (metres), and the feet's height in the video in body
// heights (minus the box bottom, or the top plus the median body height when clipped).
// footBand > 0: the mean height of the points within footBand metres above the lowest one
// (the soles and feet: less tied to the one beam that grazes the lowest point).
std::vector<double> lidarFootSignal(const std::vector<std::vector<Eigen::Vector3f>>& points,
                                    int minPoints, double footBand = 0.0);
std::vector<double> videoFootSignal(const std::vector<std::optional<Box2d>>& boxes,
                                    int imageHeight);

// `times[i]` is LiDAR frame i's time; `points[i]` the performer's points in it (may be empty).
std::vector<PeakCandidate> lidarJumpCandidates(
    const std::vector<double>& times, const std::vector<std::vector<Eigen::Vector3f>>& points,
    const LidarPeakOptions& options = {});

struct VideoPeakOptions {
  double minProminence = 0.12;    // body heights (a 0.3 m jump of a 1.75 m person is 0.17)
  double halfWindow = 0.2;        // seconds
  double bodyHeight = 1.75;       // metres assumed for the known curvature g / bodyHeight
  int imageHeight = 0;            // > 0: boxes reaching the bottom row use their top instead
  double flightHalfWindow = 0.2;  // as LidarPeakOptions::flightHalfWindow
};
// `times[j]` is video frame j's time; `boxes[j]` the performer's box or nullopt.
std::vector<PeakCandidate> videoJumpCandidates(const std::vector<double>& times,
                                               const std::vector<std::optional<Box2d>>& boxes,
                                               const VideoPeakOptions& options = {});

// The performer's box per video frame out of tracked detections: the tracks that overlap
// the known performer boxes (`hints`, e.g. the labels' bbox per LiDAR frame mapped to its
// video frame) most; without hints, the longest track. Returns `frameCount` entries.
std::vector<std::optional<Box2d>> performerBoxes(const std::vector<Detection>& detections,
                                                 const std::vector<std::pair<int, Box2d>>& hints,
                                                 int frameCount);

}  // namespace s4d::sync
