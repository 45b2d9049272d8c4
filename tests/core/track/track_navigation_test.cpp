// Picking a track under a pixel, jumping between track ends, the performer's gaps.

#include <gtest/gtest.h>

#include "core/track/track_navigation.h"

namespace s4d::track {
namespace {

Detection box(int frame, int id, double x1, double y1, double x2, double y2) {
  Detection d;
  d.frame = frame;
  d.trackId = id;
  d.box = {x1, y1, x2, y2};
  return d;
}

TEST(TrackNavigation, PixelPicksTheSmallestBoxContainingIt) {
  const std::vector<Detection> b = {box(3, 1, 0, 0, 100, 200), box(3, 2, 40, 50, 60, 90),
                                    box(4, 7, 0, 0, 500, 500), box(3, -1, 0, 0, 10, 10)};
  EXPECT_EQ(trackAtPixel(b, 3, 50, 60), 2);
  EXPECT_EQ(trackAtPixel(b, 3, 10, 150), 1);
  EXPECT_EQ(trackAtPixel(b, 3, 5, 5), 1);  // the untracked box is not a track
  EXPECT_EQ(trackAtPixel(b, 3, 300, 300), -1);
  EXPECT_EQ(trackAtPixel(b, 4, 300, 300), 7);
}

TEST(TrackNavigation, NextAndPreviousTrackEnds) {
  std::vector<Detection> b;
  for (int f = 5; f <= 9; ++f) b.push_back(box(f, 1, 0, 0, 1, 1));
  for (int f = 20; f <= 30; ++f) b.push_back(box(f, 2, 0, 0, 1, 1));
  EXPECT_EQ(adjacentTrackEnd(b, 0, +1), 5);
  EXPECT_EQ(adjacentTrackEnd(b, 5, +1), 9);
  EXPECT_EQ(adjacentTrackEnd(b, 9, +1), 20);
  EXPECT_EQ(adjacentTrackEnd(b, 30, +1), std::nullopt);
  EXPECT_EQ(adjacentTrackEnd(b, 20, -1), 9);
  EXPECT_EQ(adjacentTrackEnd(b, 5, -1), std::nullopt);
}

TEST(TrackNavigation, PerformerGapsSkipMarkedFrames) {
  ProjectTracks t;
  for (int f : {0, 1, 2, 6, 7, 10}) t.boxes.push_back(box(f, 4, 0, 0, 1, 1));
  EXPECT_TRUE(performerGaps(t).empty());  // no performer mark
  t.performer = 4;
  t.states[{4, 8}] = TrackFrameState::kOccluded;
  const auto gaps = performerGaps(t);
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_EQ(gaps[0].firstFrame, 3);
  EXPECT_EQ(gaps[0].lastFrame, 5);
  EXPECT_EQ(gaps[1].firstFrame, 9);
  EXPECT_EQ(gaps[1].lastFrame, 9);
}

}  // namespace
}  // namespace s4d::track
