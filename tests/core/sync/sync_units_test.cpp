// Closed-form cases for peaks, clock fits and peak matching.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/base/error.h"
#include "core/sync/clock_model.h"
#include "core/sync/jump_peaks.h"
#include "core/sync/peak_detection.h"
#include "core/sync/peak_matching.h"
#include "core/sync/stream_peaks.h"

namespace s4d::sync {
namespace {

// A ballistic hop of height h with apex at ta, sampled at `rate`.
double hop(double t, double ta, double h) {
  return std::max(0.0, h - 4.905 * (t - ta) * (t - ta));
}

TEST(PeakDetection, ProminenceAndSubSampleApex) {
  std::vector<double> t, v;
  for (int k = 0; k < 400; ++k) {
    t.push_back(k / 100.0);
    v.push_back(hop(t.back(), 1.0037, 0.3) + hop(t.back(), 2.5011, 0.1));
  }
  const auto peaks = findPeaks(t, v, {0.2, 0});
  ASSERT_EQ(peaks.size(), 1u);  // the 0.1 m hop is not prominent enough
  EXPECT_NEAR(peaks[0].prominence, 0.3, 1e-3);
  EXPECT_NEAR(refinePeakTime(t, v, peaks[0].index, {0.1, 0}), 1.0037, 1e-9);
  EXPECT_NEAR(refinePeakTime(t, v, peaks[0].index, {0.1, 9.81}), 1.0037, 1e-9);
}

TEST(PeakDetection, NaNGapsAndBadInput) {
  std::vector<double> t{0, 1, 2, 3, 4}, v{0, 1, std::nan(""), 1, 0};
  EXPECT_EQ(findPeaks(t, v, {0.5, 0}).size(), 1u);  // 1, gap, 1: one plateau, not two peaks
  v = {0, 1, std::nan(""), 2, 0};
  const auto p = findPeaks(t, v, {0.5, 0});
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].index, 3u);
  EXPECT_THROW(findPeaks({0, 1}, {0}), InvalidArgument);
  EXPECT_THROW(findPeaks({0, 0, 1}, {0, 1, 0}), InvalidArgument);
}

TEST(JumpPeaks, BothFeetRuleOfThePublicTools) {
  FootHeights f;
  for (int k = 0; k < 600; ++k) {
    const double t = k / 100.0;
    f.times.push_back(t);
    f.left.push_back(0.1 + hop(t, 1.0, 0.3) + hop(t, 3.0, 0.3) + hop(t, 5.0, 0.3));
    // Jump 2: right foot 8 frames late (> 5); jump 3: right foot 0.1 m lower (> 0.05).
    f.right.push_back(0.1 + hop(t, 1.02, 0.3) + hop(t, 3.08, 0.3) + hop(t, 5.0, 0.2));
  }
  const auto jumps = detectJumpPeaks(f);
  ASSERT_EQ(jumps.size(), 1u);
  EXPECT_NEAR(jumps[0].time, 1.01, 0.002);
  EXPECT_NEAR(jumps[0].height, 0.4, 1e-3);
}

TEST(ClockModel, OneAndTwoPairsAndRoundTrip) {
  ClockFitOptions o;
  o.minDriftSpan = 1.0;
  const ClockFit one = fitClock({{2.0, 1000.5}}, o);
  EXPECT_DOUBLE_EQ(one.clock.segments[0].model.offset, 998.5);
  EXPECT_EQ(one.clock.segments[0].model.drift, 0.0);
  const ClockModel truth{1634710213.75, -2e-4};
  std::vector<PeakPair> pairs;
  for (const double s : {2.0, 3.0, 15.0, 16.0}) pairs.push_back({s, truth.toMaster(s)});
  const ClockFit fit = fitClock(pairs, o);
  ASSERT_EQ(fit.clock.segments.size(), 1u);
  EXPECT_NEAR(fit.clock.segments[0].model.offset, truth.offset, 1e-6);
  EXPECT_NEAR(fit.clock.segments[0].model.drift, truth.drift, 1e-7);  // Unix-time rounding
  EXPECT_LT(fit.rms(), 1e-6);
  EXPECT_NEAR(fit.clock.toStream(fit.clock.toMaster(7.25)), 7.25, 1e-6);
  EXPECT_THROW(fitClock({}), InvalidArgument);
  EXPECT_THROW(fitClock({{std::nan(""), 1}}), InvalidArgument);
}

TEST(ClockModel, FrameDropMakesTwoSegments) {
  // 10 IMU frames (0.1 s) lost between t = 10 and t = 30.
  std::vector<PeakPair> pairs{{2, 102}, {3, 103}, {30, 130.1}, {31, 131.1}};
  const ClockFit fit = fitClock(pairs);
  ASSERT_EQ(fit.clock.segments.size(), 2u);
  EXPECT_NEAR(fit.clock.segments[0].model.offset, 100, 1e-9);
  EXPECT_NEAR(fit.clock.segments[1].model.offset, 100.1, 1e-9);
  EXPECT_NEAR(fit.clock.segments[1].streamStart, 16.5, 1e-12);
  EXPECT_NEAR(fit.clock.toMaster(31), 131.1, 1e-9);
  EXPECT_EQ(nearestStreamFrame(fit.clock, 131.1, 100, 4000), 3100);
  EXPECT_EQ(nearestStreamFrame(fit.clock, 50.0, 100, 4000), -1);
}

TEST(ClockModel, OneNoisyPeakIsAnOutlierNotAFrameDrop) {
  // Video peaks timed to a frame (33 ms) with one 45 ms outlier: still one segment.
  std::vector<PeakPair> pairs{{2, 102.01}, {6, 106.0}, {10, 110.045}, {14, 113.99}, {18, 118.0}};
  const ClockFit fit = fitClock(pairs);
  EXPECT_EQ(fit.clock.segments.size(), 1u);
  EXPECT_FALSE(fit.frameDrop());
  EXPECT_GT(fit.residuals[2], 0.03);  // the outlier shows as its residual
  // The last pair alone disagreeing (nothing after it to confirm a drop): one segment.
  pairs = {{2, 102}, {6, 106}, {10, 110}, {14, 114.2}};
  EXPECT_FALSE(fitClock(pairs).frameDrop());
  // A consistent 0.2 s loss seen by the last two pairs: two segments.
  pairs = {{2, 102}, {6, 106}, {10, 110.2}, {14, 114.2}};
  const ClockFit drop = fitClock(pairs);
  ASSERT_TRUE(drop.frameDrop());
  EXPECT_NEAR(drop.clock.segments[1].model.offset - drop.clock.segments[0].model.offset, 0.2, 1e-9);
  EXPECT_NEAR(drop.clock.segments[1].streamStart, 8.0, 1e-12);
}

TEST(PeakMatching, DifferentCountsByIntervals) {
  const std::vector<double> master{1000.8, 1001.85, 1004.1, 1015.15};
  // The stream missed the first jump and saw a spurious one.
  const std::vector<double> stream{1.25, 2.35, 3.5, 14.55};
  const PeakMatch m = matchPeaks(stream, master);
  ASSERT_EQ(m.pairs.size(), 3u);
  EXPECT_NEAR(m.shift, 1000.6, 1e-9);
  EXPECT_EQ(m.indices[0].first, 0u);
  EXPECT_EQ(m.indices[0].second, 1u);
  EXPECT_FALSE(m.ambiguous);
  EXPECT_TRUE(matchPeaks({}, master).pairs.empty());
  // Two peaks 1.05 s apart fit both the first and the last pair of a symmetric pattern.
  const PeakMatch amb = matchPeaks({0.0, 1.05}, {10.0, 11.05, 20.0, 21.05});
  EXPECT_TRUE(amb.ambiguous);
  EXPECT_FALSE(amb.message.empty());
}

TEST(StreamPeaks, LidarLowestPointAndVideoBoxBottom) {
  std::vector<double> t;
  std::vector<std::vector<Eigen::Vector3f>> pts;
  std::vector<std::optional<Box2d>> boxes;
  for (int i = 0; i < 80; ++i) {
    t.push_back(1e9 + i / 20.0);
    const double z = hop(i / 20.0, 2.013, 0.3);
    pts.push_back({{0, 0, float(z + 0.05)}, {0, 0, float(z + 1.0)}, {0, 0, float(z + 1.6)}});
    Box2d b{100, 200 - 200 * z, 150, 550 - 200 * z};  // 1.75 m = 350 px
    boxes.push_back(i == 40 ? std::optional<Box2d>() : b);
  }
  pts[10].clear();
  const auto l = lidarJumpCandidates(t, pts);
  ASSERT_EQ(l.size(), 1u);
  EXPECT_NEAR(l[0].time - 1e9, 2.013, 1e-4);
  std::vector<double> tv;
  for (int i = 0; i < 80; ++i) tv.push_back(i / 20.0);
  const auto v = videoJumpCandidates(tv, boxes, {0.08, 0.2, 1.75, 0});
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NEAR(v[0].time, 2.013, 2e-3);
  EXPECT_THROW(lidarJumpCandidates({0.0}, {}), InvalidArgument);
}

// The tracker switched the performer's identity late (track 2 holds the last 15 of 200 frames,
// under a tenth of track 1's evidence): both are the performer's. A passer-by (track 3) whose
// box overlaps the performer's in 5 of its 20 hinted frames is not.
TEST(StreamPeaks, PerformerBoxesKeepALateShortTrackAfterAnIdentitySwitch) {
  std::vector<Detection> dets;
  std::vector<std::pair<int, Box2d>> hints;
  const auto performer = [](int j) { return Box2d{100.0 + j, 100, 160.0 + j, 300}; };
  for (int j = 0; j < 200; ++j) {
    dets.push_back({j, j < 185 ? 1 : 2, performer(j)});
    if (j % 3 == 0) hints.push_back({j, performer(j)});
    if (j >= 60 && j < 120) {
      const double x = performer(j).x1 + 3.0 * (j - 90);  // IoU > 0.5 for j = 84..96
      dets.push_back({j, 3, Box2d{x, 105, x + 60, 305}});
    }
  }
  const std::vector<std::optional<Box2d>> boxes = performerBoxes(dets, hints, 200);
  ASSERT_EQ(boxes.size(), 200u);
  int performerFrames = 0, passerFrames = 0;
  for (int j = 0; j < 200; ++j) {
    ASSERT_TRUE(boxes[j].has_value()) << "frame " << j;
    const bool isPerformer = boxes[j]->x1 == performer(j).x1;
    performerFrames += isPerformer ? 1 : 0;
    passerFrames += isPerformer ? 0 : 1;
  }
  EXPECT_EQ(performerFrames, 200);
  EXPECT_EQ(passerFrames, 0);
}

}  // namespace
}  // namespace s4d::sync
