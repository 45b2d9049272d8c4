// Picking a track under a pixel, jumping between track ends, the performer's gaps.

#include <gtest/gtest.h>

#include "core/base/error.h"
#include "core/track/performer_coverage.h"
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

namespace s4d::track {
namespace {

TEST(PerformerCoverage, FlagsFramesWhosePointsFallOutsideThePerformersBox) {
  ProjectTracks t;
  Detection d;
  d.trackId = 3;
  d.box = {100, 100, 200, 300};
  for (int f : {0, 1, 2}) {
    d.frame = f;
    t.boxes.push_back(d);
  }
  auto cloud = [](double x, double y, int n) {
    CoverageFrame c;
    for (int i = 0; i < n; ++i) c.pixels.push_back({x + i % 5, y + i / 5});
    return c;
  };
  std::vector<CoverageFrame> frames = {cloud(150, 200, 20), cloud(400, 200, 20), cloud(150, 200, 5),
                                       cloud(150, 200, 20), cloud(150, 200, 20)};
  for (int i = 0; i < 5; ++i) frames[std::size_t(i)].videoFrame = i;
  EXPECT_TRUE(uncoveredPerformerFrames(frames, t).empty());  // no performer mark yet
  t.performer = 3;
  t.states[{3, 4}] = TrackFrameState::kOccluded;
  const auto bad = uncoveredPerformerFrames(frames, t);
  // Frame 1: points beside the box; frame 2: too few points; frame 3: no box; 4: marked.
  ASSERT_EQ(bad.size(), 2u);
  EXPECT_EQ(bad[0].videoFrame, 1);
  EXPECT_DOUBLE_EQ(bad[0].insideShare, 0.0);
  EXPECT_EQ(bad[0].points, 20);
  EXPECT_EQ(bad[1].videoFrame, 3);
  CoverageOptions o;
  o.minInsideShare = 2;
  EXPECT_THROW(uncoveredPerformerFrames(frames, t, o), InvalidArgument);
}

}  // namespace
}  // namespace s4d::track
