// The tracker on scripted scenes whose right answer is known.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "core/base/error.h"
#include "core/track/box_kalman.h"
#include "core/track/box_similarity.h"
#include "core/track/tracker.h"

namespace s4d::track {
namespace {

Detection det(int frame, double cx, double cy, double w = 60, double h = 160) {
  Detection d;
  d.frame = frame;
  d.box = {cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2};
  return d;
}

TEST(BoxSimilarity, IouClosedForm) {
  // Two 10x10 boxes overlapping by 5x10: 50 / 150.
  EXPECT_NEAR(boxIou({0, 0, 10, 10}, {5, 0, 15, 10}), 1.0 / 3.0, 1e-12);
  EXPECT_EQ(boxIou({0, 0, 10, 10}, {20, 0, 30, 10}), 0.0);
  EXPECT_EQ(boxIou({0, 0, 0, 10}, {0, 0, 10, 10}), 0.0);
  EXPECT_NEAR(boxIou({0, 0, 10, 10}, {0, 0, 10, 10}), 1.0, 1e-12);
}

TEST(BoxSimilarity, OksClosedForm) {
  CocoSkeleton a{}, b{};
  for (int j = 0; j < kCocoJointCount; ++j) {
    a[j] = {100.0 + j, 200.0, 2};
    b[j] = a[j];
  }
  EXPECT_NEAR(keypointSimilarity(a, b, 1000), 1.0, 1e-12);
  // Only the left hip (sigma 0.107) seen on both sides, 5 px off, area 400:
  // exp(-25 / (2 * 400 * 0.214^2)).
  for (int j = 0; j < kCocoJointCount; ++j) b[j].confidence = j == 11 ? 2 : 0;
  b[11].x += 5;
  OksOptions one;
  one.minJoints = 1;
  EXPECT_NEAR(keypointSimilarity(a, b, 400, 0, 0, one), std::exp(-25.0 / (2 * 400 * 0.214 * 0.214)),
              1e-12);
  EXPECT_EQ(keypointSimilarity(a, b, 400), -1.0);  // 1 joint < default minJoints
  // The shift moves a onto b.
  EXPECT_NEAR(keypointSimilarity(a, b, 400, 5, 0, one), 1.0, 1e-12);
  EXPECT_EQ(keypointSimilarity(a, a, 0), -1.0);
}

TEST(BoxKalman, ConstantVelocityIsLearned) {
  BoxKalman kf(det(0, 100, 300).box, {});
  for (int f = 1; f <= 30; ++f) {
    kf.predict();
    kf.update(det(f, 100 + 4.0 * f, 300 - 1.0 * f).box);
  }
  EXPECT_NEAR(kf.velocityX(), 4.0, 0.05);
  EXPECT_NEAR(kf.velocityY(), -1.0, 0.05);
  kf.predict();
  const Box2d b = kf.box();
  EXPECT_NEAR(0.5 * (b.x1 + b.x2), 100 + 4.0 * 31, 0.5);
  EXPECT_NEAR(b.width(), 60, 0.5);
  EXPECT_NEAR(b.height(), 160, 1.0);
}

TEST(Tracker, TwoWalkersCrossingKeepTheirIds) {
  // A walks right, B walks left on the same row; they overlap fully at frame 50.
  std::vector<Detection> dets;
  for (int f = 0; f < 100; ++f) {
    dets.push_back(det(f, 200 + 8.0 * f, 500));
    dets.push_back(det(f, 1000 - 8.0 * f, 500));
  }
  const TrackerResult r = trackDetections(dets);
  EXPECT_EQ(r.trackCount, 2);
  EXPECT_EQ(r.untrackedCount, 0);
  // Every detection of A has one ID, every one of B another.
  std::set<int> idsA, idsB;
  for (std::size_t i = 0; i < dets.size(); ++i)
    (i % 2 ? idsB : idsA).insert(r.detections[i].trackId);
  EXPECT_EQ(idsA.size(), 1u);
  EXPECT_EQ(idsB.size(), 1u);
  EXPECT_NE(*idsA.begin(), *idsB.begin());
}

TEST(Tracker, BirthAfterMinHitsDeathAfterMaxMisses) {
  TrackerOptions o;
  o.minHits = 3;
  o.maxMisses = 5;
  std::vector<Detection> dets;
  // A 2-frame flicker never becomes a track.
  dets.push_back(det(0, 1500, 200));
  dets.push_back(det(1, 1500, 200));
  // A person seen on frames 0-9, gone 5 frames (kept), back 15-19, gone 6 (ends), back 26-30.
  for (int f = 0; f < 10; ++f) dets.push_back(det(f, 300, 500));
  for (int f = 15; f < 20; ++f) dets.push_back(det(f, 300, 500));
  for (int f = 26; f < 31; ++f) dets.push_back(det(f, 300, 500));
  const TrackerResult r = trackDetections(dets, o);
  EXPECT_EQ(r.detections[0].trackId, -1);
  EXPECT_EQ(r.detections[1].trackId, -1);
  // The first three hits get the ID once it is confirmed (offline).
  EXPECT_EQ(r.detections[2].trackId, 1);
  for (std::size_t i = 2; i < 17; ++i) EXPECT_EQ(r.detections[i].trackId, 1) << i;
  for (std::size_t i = 17; i < r.detections.size(); ++i) EXPECT_EQ(r.detections[i].trackId, 2);
  EXPECT_EQ(r.trackCount, 2);
  EXPECT_EQ(r.untrackedCount, 2);
}

TEST(Tracker, InputOrderIsKeptAndBadBoxesAreSkipped) {
  std::vector<Detection> dets;
  for (int f = 9; f >= 0; --f) dets.push_back(det(f, 300 + f, 500));
  Detection nan = det(4, 300, 500);
  nan.box.x1 = std::nan("");
  dets.push_back(nan);
  Detection empty = det(5, 300, 500, 0, 0);
  dets.push_back(empty);
  const TrackerResult r = trackDetections(dets);
  ASSERT_EQ(r.detections.size(), dets.size());
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(r.detections[i].frame, 9 - i);
    EXPECT_EQ(r.detections[i].trackId, 1);
  }
  EXPECT_EQ(r.detections[10].trackId, -1);
  EXPECT_EQ(r.detections[11].trackId, -1);
}

TEST(Tracker, KeypointsSeparateOverlappingBoxes) {
  // Two people with the same box (one behind the other); box IoU alone cannot tell which
  // is which when the detector swaps their order, the skeletons can.
  auto person = [](int frame, double cx) {
    Detection d = det(frame, 510, 500, 100, 200);
    d.hasKeypoints = true;
    for (int j = 0; j < kCocoJointCount; ++j)
      d.keypoints[j] = {cx - 30 + 4.0 * j, 420.0 + 9 * j, 2};
    return d;
  };
  std::vector<Detection> dets;
  for (int f = 0; f < 40; ++f) {
    // Order in the list alternates; positions stay.
    if (f % 2) {
      dets.push_back(person(f, 520));
      dets.push_back(person(f, 500));
    } else {
      dets.push_back(person(f, 500));
      dets.push_back(person(f, 520));
    }
  }
  const TrackerResult r = trackDetections(dets);
  std::map<int, std::set<int>> idsByPosition;
  for (const Detection& d : r.detections) {
    idsByPosition[int(std::lround(d.keypoints[0].x + 30))].insert(d.trackId);
  }
  ASSERT_EQ(idsByPosition.size(), 2u);
  EXPECT_EQ(idsByPosition[500].size(), 1u);
  EXPECT_EQ(idsByPosition[520].size(), 1u);
  EXPECT_NE(*idsByPosition[500].begin(), *idsByPosition[520].begin());
  // Boxes only: the identities follow the list order and mix.
  TrackerOptions boxesOnly;
  boxesOnly.keypointWeight = 0;
  std::set<int> idsAt500;
  for (const Detection& d : trackDetections(dets, boxesOnly).detections) {
    if (std::lround(d.keypoints[0].x + 30) == 500) idsAt500.insert(d.trackId);
  }
  EXPECT_GT(idsAt500.size(), 1u);
}

TEST(Tracker, OptionsAreChecked) {
  TrackerOptions o;
  o.minHits = 0;
  EXPECT_THROW(o.check(), InvalidArgument);
  o = {};
  o.minSimilarity = 1.5;
  EXPECT_THROW(trackDetections({}, o), InvalidArgument);
  o = {};
  o.kalman.measurementAreaStd = std::nan("");
  EXPECT_THROW(o.check(), InvalidArgument);
  EXPECT_NO_THROW(TrackerOptions{}.check());
  EXPECT_EQ(trackDetections({}).trackCount, 0);
}

}  // namespace
}  // namespace s4d::track
