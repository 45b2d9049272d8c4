// Track edits, join hints and review checks on small hand-made track sets.

#include <gtest/gtest.h>

#include <cmath>

#include "core/base/error.h"
#include "core/track/join_hints.h"
#include "core/track/track_edits.h"
#include "core/track/track_review.h"
#include "core/track/track_set.h"

namespace s4d::track {
namespace {

Detection box(int frame, int id, double cx, double cy = 500, double h = 200) {
  Detection d;
  d.frame = frame;
  d.trackId = id;
  d.box = {cx - h / 4, cy - h / 2, cx + h / 4, cy + h / 2};
  return d;
}

// Track 1 on frames 0-9, track 2 on frames 5-14, track 3 on frames 20-24.
std::vector<Detection> sample() {
  std::vector<Detection> t;
  for (int f = 0; f < 10; ++f) t.push_back(box(f, 1, 100 + f));
  for (int f = 5; f < 15; ++f) t.push_back(box(f, 2, 800));
  for (int f = 20; f < 25; ++f) t.push_back(box(f, 3, 300));
  return t;
}

int count(const std::vector<Detection>& t, int id) {
  return int(boxesOfTrack(t, id).size());
}

TEST(TrackSet, SpansAndFreeId) {
  const auto spans = trackSpans(sample());
  ASSERT_EQ(spans.size(), 3u);
  EXPECT_EQ(spans[1].id, 2);
  EXPECT_EQ(spans[1].firstFrame, 5);
  EXPECT_EQ(spans[1].lastFrame, 14);
  EXPECT_EQ(spans[1].boxCount, 10);
  EXPECT_EQ(nextFreeTrackId(sample()), 4);
  EXPECT_EQ(nextFreeTrackId({}), 1);
}

TEST(TrackEdits, MergeRefusesOverlapAndJoinsOtherwise) {
  const auto t = sample();
  const auto refused = mergeTracks(t, 1, 2);
  EXPECT_FALSE(refused.applied);
  EXPECT_NE(refused.explanation.find("frames 5-9"), std::string::npos) << refused.explanation;
  EXPECT_EQ(refused.tracks.size(), t.size());
  const auto merged = mergeTracks(t, 1, 3);
  ASSERT_TRUE(merged.applied) << merged.explanation;
  EXPECT_EQ(count(merged.tracks, 1), 15);
  EXPECT_EQ(count(merged.tracks, 3), 0);
  EXPECT_FALSE(mergeTracks(t, 1, 1).applied);
  EXPECT_FALSE(mergeTracks(t, 1, 42).applied);
}

TEST(TrackEdits, ReassignOneFrameOrFromFrameOn) {
  const auto t = sample();
  // Track 2 has boxes on 5-14: moving 1's frames >= 3 into 2 clashes on 5-9.
  const auto clash = reassignTrackId(t, 1, 2, 3, ReassignScope::kFromFrameOn);
  EXPECT_FALSE(clash.applied);
  EXPECT_NE(clash.explanation.find("5-9"), std::string::npos) << clash.explanation;
  const auto one = reassignTrackId(t, 1, 7, 4, ReassignScope::kOneFrame);
  ASSERT_TRUE(one.applied);
  EXPECT_EQ(count(one.tracks, 7), 1);
  EXPECT_EQ(count(one.tracks, 1), 9);
  const auto on = reassignTrackId(t, 2, 3, 10, ReassignScope::kFromFrameOn);
  ASSERT_TRUE(on.applied);
  EXPECT_EQ(count(on.tracks, 3), 10);
  EXPECT_FALSE(reassignTrackId(t, 1, 5, 50, ReassignScope::kOneFrame).applied);
}

TEST(TrackEdits, SplitDeleteInterpolate) {
  const auto t = sample();
  const auto split = splitTrack(t, 1, 6);
  ASSERT_TRUE(split.applied);
  EXPECT_EQ(count(split.tracks, 1), 6);
  EXPECT_EQ(count(split.tracks, 4), 4);
  EXPECT_FALSE(splitTrack(t, 1, 0).applied);     // nothing before frame 0
  EXPECT_FALSE(splitTrack(t, 1, 6, 2).applied);  // ID 2 in use

  const auto range = deleteTrack(t, 2, 7, 8);
  ASSERT_TRUE(range.applied);
  EXPECT_EQ(count(range.tracks, 2), 8);
  EXPECT_EQ(range.tracks.size(), t.size() - 2);
  const auto all = deleteTrack(t, 3);
  EXPECT_EQ(count(all.tracks, 3), 0);
  EXPECT_FALSE(deleteTrack(t, 9).applied);

  // Keyframes at 0 (x 100) and 4 (x 140): frames 1-3 at 110, 120, 130.
  std::vector<Detection> keys = {box(0, 5, 100), box(4, 5, 140), box(20, 5, 140)};
  keys[0].hasKeypoints = keys[1].hasKeypoints = true;
  keys[0].keypoints[0] = {10, 20, 2};
  keys[1].keypoints[0] = {50, 60, 1};
  const auto filled = interpolateTrack(keys, 5, 0, 1000, 10);
  ASSERT_TRUE(filled.applied) << filled.explanation;
  const auto idx = boxesOfTrack(filled.tracks, 5);
  ASSERT_EQ(idx.size(), 6u);  // the 16-frame gap exceeds maxGap 10
  const Detection& mid = filled.tracks[idx[2]];
  EXPECT_EQ(mid.frame, 2);
  EXPECT_DOUBLE_EQ(0.5 * (mid.box.x1 + mid.box.x2), 120);
  EXPECT_TRUE(mid.hasKeypoints);
  EXPECT_DOUBLE_EQ(mid.keypoints[0].x, 30);
  EXPECT_DOUBLE_EQ(mid.keypoints[0].confidence, 1);
  EXPECT_FALSE(interpolateTrack(t, 1).applied);  // no gaps
}

TEST(JoinHints, RankExtrapolatedContinuationFirst) {
  std::vector<Detection> t;
  // Track 1 walks right 10 px/frame on frames 0-19 (ends at x 290).
  for (int f = 0; f < 20; ++f) t.push_back(box(f, 1, 100 + 10.0 * f));
  // Track 2 starts at frame 25 where 1 would be (x 350); track 3 at the same time far away.
  for (int f = 25; f < 40; ++f) t.push_back(box(f, 2, 350 + 10.0 * (f - 25)));
  for (int f = 25; f < 40; ++f) t.push_back(box(f, 3, 1200));
  // Track 4 starts where 1 stopped (no extrapolation), half its size.
  for (int f = 24; f < 30; ++f) t.push_back(box(f, 4, 290, 500, 100));
  const auto hints = suggestJoins(t);
  ASSERT_FALSE(hints.empty());
  EXPECT_EQ(hints[0].endingId, 1);
  EXPECT_EQ(hints[0].startingId, 2);
  EXPECT_EQ(hints[0].gap, 6);
  EXPECT_NEAR(hints[0].positionError, 0.0, 1e-9);
  EXPECT_NEAR(hints[0].sizeRatio, 1.0, 1e-12);
  EXPECT_NEAR(hints[0].score, std::exp(-5.0 / 60.0), 1e-9);
  for (const JoinHint& h : hints) {
    EXPECT_FALSE(h.endingId == 1 && h.startingId == 3) << "far track suggested";
    EXPECT_GT(h.gap, 0);
  }
  JoinHintOptions bad;
  bad.maxGap = 0;
  EXPECT_THROW(suggestJoins(t, bad), InvalidArgument);
}

TEST(TrackReview, DuplicatesAndJumps) {
  std::vector<Detection> t;
  for (int f = 0; f < 10; ++f) t.push_back(box(f, 1, 100 + 5.0 * f));
  t.push_back(box(3, 1, 900));                   // a second box of track 1 on frame 3
  t.push_back(box(10, 1, 100 + 5.0 * 9 + 400));  // 400 px in one frame: 2 heights x 30 fps
  const auto items = reviewTracks(t);
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].issue, TrackIssue::kDuplicateId);
  EXPECT_EQ(items[0].frame, 3);
  EXPECT_EQ(items[0].value, 2);
  EXPECT_EQ(items[1].issue, TrackIssue::kJump);
  EXPECT_EQ(items[1].frame, 10);
  EXPECT_NEAR(items[1].value, 60.0, 1e-9);
  TrackReviewOptions slow;
  slow.maxSpeedHeightsPerSecond = 100;
  EXPECT_EQ(reviewTracks(t, slow).size(), 1u);
  slow.fps = 0;
  EXPECT_THROW(reviewTracks(t, slow), InvalidArgument);
}

}  // namespace
}  // namespace s4d::track
