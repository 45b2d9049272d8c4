// The project's tracks replace the sequence's detection boxes in an overlay request: only
// they are drawn (a frame where the project has none shows none, never the file's), with the
// project's performer; without them the inputs' boxes are drawn as before.
#include <gtest/gtest.h>

#include "core/overlay/overlay_sources.h"

namespace s4d::overlay {
namespace {

Detection box(int frame, int id, double x) {
  Detection d;
  d.frame = frame;
  d.trackId = id;
  d.box = {x, 10, x + 20, 50};
  return d;
}

OverlayInputs fileInputs() {
  OverlayInputs in;
  in.boxesByVideoFrame = {{box(0, 1, 0), box(0, 2, 100)}, {box(1, 1, 5)}};
  in.performerTrack = 1;
  return in;
}

TEST(OverlayTrackBoxes, ProjectBoxesAreTheOnlyBoxesDrawn) {
  const OverlayInputs in = fileInputs();
  TrackBoxes project;
  project.byVideoFrame = {{box(0, 7, 300)}};  // nothing on frame 1
  project.performerTrack = 7;
  OverlayRequest r;
  r.trackBoxes = &project;
  r.videoFrame = 0;
  FrameOverlay o = buildFrameOverlay(in, r);
  ASSERT_EQ(o.boxes.size(), 1u);
  EXPECT_EQ(o.boxes[0].trackId, 7);
  EXPECT_TRUE(o.boxes[0].performer);
  EXPECT_DOUBLE_EQ(o.boxes[0].box.x1, 300);
  EXPECT_DOUBLE_EQ(o.boxes[0].box.x2, 320);
  EXPECT_TRUE(o.boxes[0].colour == trackColour(7));

  r.videoFrame = 1;  // the file has a box here, the project none: none drawn
  EXPECT_TRUE(buildFrameOverlay(in, r).boxes.empty());
  r.videoFrame = 5;  // past both tables
  EXPECT_TRUE(buildFrameOverlay(in, r).boxes.empty());

  r.videoFrame = 0;
  r.layers.boxes = false;
  EXPECT_TRUE(buildFrameOverlay(in, r).boxes.empty());
}

TEST(OverlayTrackBoxes, WithoutProjectBoxesTheFilesBoxesAreDrawn) {
  const OverlayInputs in = fileInputs();
  OverlayRequest r;
  r.videoFrame = 0;
  const FrameOverlay o = buildFrameOverlay(in, r);
  ASSERT_EQ(o.boxes.size(), 2u);
  EXPECT_EQ(o.boxes[0].trackId, 1);
  EXPECT_TRUE(o.boxes[0].performer);
  EXPECT_EQ(o.boxes[1].trackId, 2);
  EXPECT_FALSE(o.boxes[1].performer);
}

TEST(OverlayTrackBoxes, ThePerformerFollowsTheProjectNotTheFiles) {
  const OverlayInputs in = fileInputs();  // the files say track 1 is the performer
  TrackBoxes project;
  project.byVideoFrame = {{box(0, 1, 0), box(0, 2, 100)}};
  project.performerTrack = 2;
  OverlayRequest r;
  r.trackBoxes = &project;
  r.videoFrame = 0;
  const FrameOverlay o = buildFrameOverlay(in, r);
  ASSERT_EQ(o.boxes.size(), 2u);
  EXPECT_FALSE(o.boxes[0].performer);
  EXPECT_TRUE(o.boxes[1].performer);
}

}  // namespace
}  // namespace s4d::overlay
