#pragma once
// Multi-object tracking metrics as py-motmetrics defines them: CLEAR MOT (MOTA, MOTP as the
// mean distance of the matched pairs, ID switches, fragmentations, FP, FN, mostly tracked /
// lost) and identity metrics (IDF1, IDP, IDR) from the global min-cost ID matching.
// Per frame: previous matches are kept while their distance is valid, the rest are paired by
// minimum-cost assignment; a pairing that differs from the object's last one is a switch.

#include <cstdint>
#include <filesystem>
#include <span>
#include <unordered_map>
#include <vector>

#include "core/model/detection.h"

namespace s4d::eval {

struct MotMetrics {
  int frames = 0;
  int numObjects = 0;      // ground-truth boxes over all frames
  int numPredictions = 0;  // tracker boxes over all frames
  int numUniqueObjects = 0;
  int matches = 0;   // matched pairs that are not switches
  int switches = 0;  // matched pairs whose hypothesis differs from the object's last one
  int falsePositives = 0;
  int misses = 0;
  int fragmentations = 0;  // tracked -> missed transitions inside an object's tracked span
  int mostlyTracked = 0, partiallyTracked = 0, mostlyLost = 0;  // >= 80 %, else, < 20 %
  int idtp = 0, idfp = 0, idfn = 0;
  // Rates; NaN when their denominator is zero (as py-motmetrics).
  double mota = 0, motp = 0, idf1 = 0, idp = 0, idr = 0, recall = 0, precision = 0;
  int detections() const { return matches + switches; }
};

// Frame-by-frame event accumulation, the counterpart of py-motmetrics' MOTAccumulator.
class MotAccumulator {
 public:
  // distances: row-major objects x hypotheses; NaN or inf where a pair may not match.
  // Throws InvalidArgument for a wrong distance count or an ID twice in one frame.
  void update(std::span<const int> objectIds, std::span<const int> hypothesisIds,
              std::span<const double> distances);
  MotMetrics metrics() const;

 private:
  struct ObjectState {
    int frames = 0, tracked = 0;
    bool lastTracked = false, everTracked = false, missAfterTrack = false;
    int lastHypothesis = 0;
    bool hasLastHypothesis = false;
  };
  std::unordered_map<int, ObjectState> objects_;
  std::unordered_map<int, int> hypothesisFrames_;
  std::unordered_map<std::uint64_t, int> cooccurrences_;  // (object, hypothesis) valid pairs
  MotMetrics counts_;
  double distanceSum_ = 0;
  std::vector<int> objectOfHyp_, hypOfObject_;
  std::vector<double> scratch_;
};

struct MotEvalOptions {
  // Boxes pair when IoU >= this (py-motmetrics' distth = 1 - IoU threshold for 'iou').
  double iouThreshold = 0.5;
  void check() const;  // throws InvalidArgument unless 0 < iouThreshold <= 1
};

// Ground truth vs tracker output, frames in the union of both; distance = 1 - IoU.
// trackId is the identity on both sides. Throws InvalidArgument for an ID twice on a frame.
MotMetrics evaluateMot(std::span<const Detection> groundTruth, std::span<const Detection> tracks,
                       const MotEvalOptions& options = {});

// MOTChallenge text files (core/formats/mot_text.h); an ID twice on a frame is a
// FormatError naming the file.
MotMetrics evaluateMotFiles(const std::filesystem::path& groundTruth,
                            const std::filesystem::path& tracks,
                            const MotEvalOptions& options = {});

}  // namespace s4d::eval
