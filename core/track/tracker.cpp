#include "core/track/tracker.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "core/base/error.h"
#include "core/track/assignment.h"

namespace s4d::track {

void TrackerOptions::check() const {
  auto fail = [](const std::string& what) { throw InvalidArgument("TrackerOptions: " + what); };
  if (!(minSimilarity >= 0 && minSimilarity <= 1)) fail("minSimilarity must be in [0, 1]");
  if (!(keypointWeight >= 0 && keypointWeight <= 1)) fail("keypointWeight must be in [0, 1]");
  if (minHits < 1) fail("minHits must be at least 1");
  if (maxMisses < 0) fail("maxMisses must not be negative");
  if (!std::isfinite(minScore)) fail("minScore must be finite");
  if (oks.minJoints < 1) fail("oks.minJoints must be at least 1");
  kalman.check();
}

double associationSimilarity(const Box2d& predicted, const Detection& detection,
                             const CocoSkeleton* trackSkeleton, double shiftX, double shiftY,
                             const TrackerOptions& options) {
  const double iou = boxIou(predicted, detection.box);
  if (trackSkeleton == nullptr || !detection.hasKeypoints || options.keypointWeight <= 0)
    return iou;
  const double oks = keypointSimilarity(*trackSkeleton, detection.keypoints, predicted.area(),
                                        shiftX, shiftY, options.oks);
  if (oks < 0) return iou;
  return (1.0 - options.keypointWeight) * iou + options.keypointWeight * oks;
}

namespace {

struct LiveTrack {
  explicit LiveTrack(BoxKalman f) : filter(std::move(f)) {}
  BoxKalman filter;
  int id = -1;  // -1 while tentative
  int hits = 0;
  int misses = 0;
  std::vector<int> pending;  // detections of a tentative track, waiting for its ID
  bool hasSkeleton = false;
  CocoSkeleton skeleton{};
  double skeletonCx = 0, skeletonCy = 0;  // box centre when the skeleton was seen
  Box2d predicted;
};

bool valid(const Detection& d) {
  const Box2d& b = d.box;
  return std::isfinite(b.x1) && std::isfinite(b.y1) && std::isfinite(b.x2) && std::isfinite(b.y2) &&
         b.area() > 0;
}

class Tracker {
 public:
  Tracker(std::span<const Detection> input, const TrackerOptions& options)
      : input_(input), options_(options), nextId_(options.firstTrackId) {
    result_.detections.assign(input.begin(), input.end());
    for (Detection& d : result_.detections) d.trackId = -1;
  }

  void frame(int frame, std::span<const int> detectionIndices, int step) {
    // Predict; frames without detections in between count as misses.
    const int steps = std::min(step, options_.maxMisses + 2);
    for (LiveTrack& t : tracks_) {
      for (int k = 0; k < steps; ++k) t.filter.predict();
      t.misses += step - 1;
      t.predicted = t.filter.box();
    }
    removeDead();
    (void)frame;

    matchedTrack_.assign(detectionIndices.size(), -1);
    trackMatched_.assign(tracks_.size(), 0);
    if (options_.confirmedFirst) {
      associate(detectionIndices, true, false);
      associate(detectionIndices, false, true);
    } else {
      associate(detectionIndices, true, true);
    }

    for (std::size_t k = 0; k < detectionIndices.size(); ++k) {
      const int det = detectionIndices[k];
      if (matchedTrack_[k] >= 0) {
        accept(tracks_[matchedTrack_[k]], det);
      } else {
        tracks_.emplace_back(BoxKalman(input_[det].box, options_.kalman));
        accept(tracks_.back(), det);
        trackMatched_.push_back(1);
      }
    }
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      if (!trackMatched_[i]) ++tracks_[i].misses;
    }
    removeDead();
  }

  TrackerResult finish() {
    for (const Detection& d : result_.detections) {
      (d.trackId >= 0 ? result_.trackedCount : result_.untrackedCount)++;
    }
    result_.trackCount = nextId_ - options_.firstTrackId;
    return std::move(result_);
  }

 private:
  void associate(std::span<const int> dets, bool confirmed, bool tentative) {
    rowsTrack_.clear();
    colsDet_.clear();
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      if (trackMatched_[i]) continue;
      const bool isConfirmed = tracks_[i].id >= 0;
      if ((isConfirmed && confirmed) || (!isConfirmed && tentative)) rowsTrack_.push_back(int(i));
    }
    for (std::size_t k = 0; k < dets.size(); ++k) {
      if (matchedTrack_[k] < 0) colsDet_.push_back(int(k));
    }
    if (rowsTrack_.empty() || colsDet_.empty()) return;
    const int rows = int(rowsTrack_.size()), cols = int(colsDet_.size());
    costs_.resize(std::size_t(rows) * cols);
    for (int r = 0; r < rows; ++r) {
      const LiveTrack& t = tracks_[rowsTrack_[r]];
      const double cx = 0.5 * (t.predicted.x1 + t.predicted.x2);
      const double cy = 0.5 * (t.predicted.y1 + t.predicted.y2);
      for (int c = 0; c < cols; ++c) {
        const double sim = associationSimilarity(t.predicted, input_[dets[colsDet_[c]]],
                                                 t.hasSkeleton ? &t.skeleton : nullptr,
                                                 cx - t.skeletonCx, cy - t.skeletonCy, options_);
        costs_[std::size_t(r) * cols + c] =
            sim >= options_.minSimilarity && sim > 0 ? 1.0 - sim : kForbidden;
      }
    }
    const std::vector<int>& assigned = solver_.solve(costs_, rows, cols);
    for (int r = 0; r < rows; ++r) {
      if (assigned[r] < 0) continue;
      matchedTrack_[colsDet_[assigned[r]]] = rowsTrack_[r];
      trackMatched_[rowsTrack_[r]] = 1;
    }
  }

  void accept(LiveTrack& t, int det) {
    const Detection& d = input_[det];
    if (t.hits > 0) t.filter.update(d.box);
    ++t.hits;
    t.misses = 0;
    if (d.hasKeypoints) {
      t.hasSkeleton = true;
      t.skeleton = d.keypoints;
      t.skeletonCx = 0.5 * (d.box.x1 + d.box.x2);
      t.skeletonCy = 0.5 * (d.box.y1 + d.box.y2);
    }
    if (t.id < 0) {
      t.pending.push_back(det);
      if (t.hits >= options_.minHits) {
        t.id = nextId_++;
        for (int p : t.pending) result_.detections[p].trackId = t.id;
        t.pending.clear();
        t.pending.shrink_to_fit();
      }
    } else {
      result_.detections[det].trackId = t.id;
    }
    if (options_.outputFilteredBoxes) result_.detections[det].box = t.filter.box();
  }

  void removeDead() {
    // A tentative track dies at its first miss; a confirmed one after maxMisses.
    std::erase_if(tracks_, [&](const LiveTrack& t) {
      return t.id < 0 ? t.misses > 0 : t.misses > options_.maxMisses;
    });
  }

  std::span<const Detection> input_;
  const TrackerOptions& options_;
  TrackerResult result_;
  std::vector<LiveTrack> tracks_;
  std::vector<int> matchedTrack_, rowsTrack_, colsDet_;
  std::vector<char> trackMatched_;
  std::vector<double> costs_;
  AssignmentSolver solver_;
  int nextId_;
};

}  // namespace

TrackerResult trackDetections(std::span<const Detection> detections, const TrackerOptions& options,
                              JobContext* job) {
  options.check();
  // Frame order, input order within a frame; unusable boxes and low scores stay untracked.
  std::vector<int> order;
  order.reserve(detections.size());
  for (std::size_t i = 0; i < detections.size(); ++i) {
    if (valid(detections[i]) && detections[i].score >= options.minScore) order.push_back(int(i));
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return detections[a].frame < detections[b].frame; });

  Tracker tracker(detections, options);
  std::size_t begin = 0;
  long long previousFrame = 0;
  bool first = true;
  std::size_t framesDone = 0;
  while (begin < order.size()) {
    const int frame = detections[order[begin]].frame;
    std::size_t end = begin;
    while (end < order.size() && detections[order[end]].frame == frame) ++end;
    const long long gap = first ? 1 : static_cast<long long>(frame) - previousFrame;
    const int step = static_cast<int>(std::min<long long>(gap, 1 << 30));
    tracker.frame(frame, std::span<const int>(order.data() + begin, end - begin), step);
    previousFrame = frame;
    first = false;
    begin = end;
    if (job && (++framesDone & 255) == 0) {
      job->throwIfCancelled();
      job->reportProgress(double(begin) / double(order.size()), "tracking");
    }
  }
  if (job) job->reportProgress(1.0, "tracking");
  return tracker.finish();
}

}  // namespace s4d::track
