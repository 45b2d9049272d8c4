// Closed-form cases of the box helpers: interpolation between keyframes, NMS, scoring.
#include <gtest/gtest.h>

#include "core/base/error.h"
#include "core/detect/box_interpolation.h"
#include "core/detect/box_nms.h"
#include "core/detect/detection_scoring.h"

namespace s4d::detect {
namespace {

Detection det(int frame, double x1, double y1, double x2, double y2, double score = 1.0) {
  Detection d;
  d.frame = frame;
  d.box = {x1, y1, x2, y2};
  d.score = score;
  return d;
}

TEST(BoxInterpolation, MatchedBoxesMoveLinearlyBetweenKeyframes) {
  // IoU of the two keyframe boxes: 128 / 272.
  const std::vector<Detection> keys = {det(0, 0, 0, 10, 20, 0.5), det(4, 2, 4, 12, 24, 1.5)};
  const auto out = interpolateBetweenKeyframes(keys, {0, 4});
  ASSERT_EQ(out.size(), 5u);
  for (int f = 0; f <= 4; ++f) {
    EXPECT_EQ(out[f].frame, f);
    EXPECT_DOUBLE_EQ(out[f].box.x1, 0.5 * f);
    EXPECT_DOUBLE_EQ(out[f].box.y1, f);
    EXPECT_DOUBLE_EQ(out[f].box.x2, 10 + 0.5 * f);
    EXPECT_DOUBLE_EQ(out[f].box.y2, 20 + f);
    EXPECT_DOUBLE_EQ(out[f].score, 0.5 + 0.25 * f);
  }
}

TEST(BoxInterpolation, PairsPeopleByOverlapNotByOrder) {
  // Two people listed in opposite orders on the two keyframes.
  const std::vector<Detection> keys = {det(0, 0, 0, 10, 20), det(0, 100, 0, 110, 20),
                                       det(2, 102, 0, 112, 20), det(2, 2, 0, 12, 20)};
  const auto out = interpolateBetweenKeyframes(keys, {0, 2});
  ASSERT_EQ(out.size(), 6u);
  std::vector<double> x1;
  for (const auto& d : out)
    if (d.frame == 1) x1.push_back(d.box.x1);
  ASSERT_EQ(x1.size(), 2u);
  EXPECT_DOUBLE_EQ(x1[0], 1.0);
  EXPECT_DOUBLE_EQ(x1[1], 101.0);
}

TEST(BoxInterpolation, NoBoxesWhereThePersonIsNotSeenOnBothSides) {
  // Frame 3 is a keyframe without detections: nothing between 0..3 and 3..6; frames 6..9
  // hold boxes that do not overlap (a different person): nothing either.
  const std::vector<Detection> keys = {det(0, 0, 0, 10, 20), det(6, 0, 0, 10, 20),
                                       det(9, 50, 0, 60, 20)};
  const auto out = interpolateBetweenKeyframes(keys, {0, 3, 6, 9});
  EXPECT_EQ(out.size(), 3u);
  BoxInterpolationOptions strict;
  strict.minIou = 0.9;
  const std::vector<Detection> shifted = {det(0, 0, 0, 10, 20), det(2, 3, 0, 13, 20)};
  EXPECT_EQ(interpolateBetweenKeyframes(shifted, {0, 2}, strict).size(), 2u);  // IoU 7/13
  EXPECT_EQ(interpolateBetweenKeyframes(shifted, {0, 2}).size(), 3u);
}

TEST(BoxInterpolation, RejectsDetectionsOffTheKeyframesAndUnsortedKeyframes) {
  EXPECT_THROW(interpolateBetweenKeyframes({det(1, 0, 0, 1, 1)}, {0, 2}), InvalidArgument);
  EXPECT_THROW(interpolateBetweenKeyframes({}, {2, 0}), InvalidArgument);
  EXPECT_THROW(interpolateBetweenKeyframes({}, {0, 0}), InvalidArgument);
}

TEST(BoxNms, KeepsTheBestOfEachOverlappingGroup) {
  // a and b overlap with IoU 0.6 (b wins), c is apart, d is empty.
  const std::vector<Detection> in = {det(0, 0, 0, 10, 10, 0.5), det(0, 2.5, 0, 12.5, 10, 0.9),
                                     det(0, 50, 50, 60, 60, 0.1), det(0, 5, 5, 5, 9, 2.0)};
  const auto kept = suppressNonMaxima(in, 0.5);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_DOUBLE_EQ(kept[0].score, 0.9);
  EXPECT_DOUBLE_EQ(kept[1].score, 0.1);
  EXPECT_EQ(suppressNonMaxima(in, 0.7).size(), 3u);  // 0.6 < 0.7: both kept
  // A small box 80% inside a big one: low IoU, suppressed by containment only.
  const std::vector<Detection> nested = {det(0, 0, 0, 100, 200, 1.0),
                                         det(0, 60, 10, 110, 110, 0.5)};
  EXPECT_EQ(suppressNonMaxima(nested, 0.4).size(), 2u);
  EXPECT_EQ(suppressNonMaxima(nested, 0.4, 0.7).size(), 1u);
  EXPECT_EQ(suppressNonMaxima(nested, 0.4, 0.9).size(), 2u);
}

TEST(DetectionScoring, CountsOneToOneMatchesAtTheIouThreshold) {
  std::vector<std::vector<Box2d>> truth(3);
  truth[0] = {{0, 0, 10, 10}, {20, 0, 30, 10}};
  truth[1] = {{0, 0, 10, 10}};
  // frame 2: nobody
  const std::vector<Detection> dets = {det(0, 0, 0, 10, 10),
                                       det(0, 1, 0, 11, 10),  // both on truth 0: one TP, one FP
                                       det(1, 5, 0, 15, 10),  // IoU 1/3 < 0.5: FP and FN
                                       det(2, 0, 0, 5, 5),    // FP
                                       det(7, 0, 0, 5, 5)};   // outside the truth frames: ignored
  const DetectionScore s = scoreDetections(dets, truth);
  EXPECT_EQ(s.truePositives, 1);
  EXPECT_EQ(s.falsePositives, 3);
  EXPECT_EQ(s.falseNegatives, 2);
  EXPECT_DOUBLE_EQ(s.recall(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.precision(), 0.25);
  DetectionScoringOptions loose;
  loose.minIou = 0.3;
  loose.frames = {1};
  const DetectionScore l = scoreDetections(dets, truth, loose);
  EXPECT_EQ(l.truePositives, 1);
  EXPECT_EQ(l.falsePositives, 0);
  EXPECT_EQ(l.falseNegatives, 0);
}

}  // namespace
}  // namespace s4d::detect
