// Human segmentation on constructed scenes with a known answer: a box-shaped "person" standing on
// a floor next to a wall and a second, shorter object.
#include "core/points/human_segmentation.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/base/error.h"

namespace s4d::points {
namespace {

struct Scene {
  PointCloud cloud;
  std::vector<std::uint32_t> person;  // indices of the person's points
  std::vector<std::uint32_t> other;   // the second object
};

std::uint32_t add(Scene& s, double x, double y, double z) {
  s.cloud.xyz.emplace_back(float(x), float(y), float(z));
  return std::uint32_t(s.cloud.size() - 1);
}

// Surface samples of an axis-aligned box [lo, hi] (the four sides and the top) every `step`.
void boxSurface(Scene& s, Eigen::Vector3d lo, Eigen::Vector3d hi, double step,
                std::vector<std::uint32_t>* ids) {
  auto put = [&](double x, double y, double z) {
    const auto i = add(s, x, y, z);
    if (ids) ids->push_back(i);
  };
  for (double z = lo.z(); z <= hi.z() + 1e-9; z += step) {
    for (double x = lo.x(); x <= hi.x() + 1e-9; x += step) put(x, lo.y(), z), put(x, hi.y(), z);
    for (double y = lo.y() + step; y < hi.y() - 1e-9; y += step)
      put(lo.x(), y, z), put(hi.x(), y, z);
  }
  for (double x = lo.x() + step; x < hi.x() - 1e-9; x += step)
    for (double y = lo.y() + step; y < hi.y() - 1e-9; y += step) put(x, y, hi.z());
}

// Floor z = slope * x (+ noise), a wall at x = 1.0, the person at the origin (0.4 x 0.3 x 1.6
// from 0.15 m up: the feet are not sampled so that ground removal cannot take person points),
// a 1 m high box at (0.8, -0.7).
Scene room(double slope = 0.0, unsigned seed = 1) {
  Scene s;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 0.005);
  for (double x = -3; x <= 3; x += 0.05)
    for (double y = -3; y <= 3; y += 0.05) add(s, x, y, slope * x + noise(rng));
  for (double y = -3; y <= 3; y += 0.05)
    for (double z = 0.0; z <= 3.0; z += 0.05) add(s, 1.0, y, slope * 1.0 + z);
  const double base = 0.15;
  boxSurface(s, {-0.2, -0.15, base}, {0.2, 0.15, base + 1.6}, 0.04, &s.person);
  boxSurface(s, {0.55, -0.95, slope * 0.8 + 0.1}, {0.75, -0.45, slope * 0.8 + 1.0}, 0.05, &s.other);
  return s;
}

TEST(HumanSegmentation, KeepsThePersonNotTheWallOrTheNeighbour) {
  const Scene s = room();
  const HumanSegment h = segmentHuman(s.cloud, {0.1, 0.05, 0.9});
  EXPECT_TRUE(h.valid) << h.reason;
  EXPECT_TRUE(h.reason.empty());
  EXPECT_EQ(h.indices, s.person);  // exactly: no floor, wall or neighbour point
  EXPECT_NEAR(h.centroid.x(), 0.0, 0.01);
  EXPECT_NEAR(h.centroid.y(), 0.0, 0.01);
  ASSERT_TRUE(h.groundHeight.has_value());
  EXPECT_NEAR(*h.groundHeight, 0.0, 0.01);
  EXPECT_GT(h.groundPoints, 1000u);
  EXPECT_GE(h.clusters, 3u);  // person, neighbour, wall
}

TEST(HumanSegmentation, TheNearestPlausibleClusterWins) {
  const Scene s = room();
  // Predicted next to the neighbour: it is the body now (shorter, but plausible).
  const HumanSegment h = segmentHuman(s.cloud, {0.7, -0.75, 0.6});
  EXPECT_TRUE(h.valid) << h.reason;
  EXPECT_EQ(h.indices, s.other);
}

TEST(HumanSegmentation, GroundRemovedOnARamp) {
  const double slope = std::tan(10 * M_PI / 180);
  const Scene s = room(slope, 2);
  const HumanSegment h = segmentHuman(s.cloud, {0.0, 0.1, 1.0});
  EXPECT_TRUE(h.valid) << h.reason;
  EXPECT_EQ(h.indices, s.person);
}

TEST(HumanSegmentation, NanPointsAreIgnored) {
  Scene s = room();
  const HumanSegment clean = segmentHuman(s.cloud, {0.1, 0.05, 0.9});
  // NaNs appended (indices after the real points) and a NaN coordinate in the middle of the
  // person's range of indices would change nothing but that index.
  const float nan = std::nanf("");
  for (int k = 0; k < 50; ++k) s.cloud.xyz.emplace_back(nan, 0.f, 0.5f);
  s.cloud.xyz.emplace_back(0.f, std::numeric_limits<float>::infinity(), 1.f);
  const std::uint32_t hit = s.person[10];
  s.cloud.xyz[hit].z() = nan;
  const HumanSegment h = segmentHuman(s.cloud, {0.1, 0.05, 0.9});
  std::vector<std::uint32_t> expected = clean.indices;
  expected.erase(std::find(expected.begin(), expected.end(), hit));
  EXPECT_TRUE(h.valid);
  EXPECT_EQ(h.indices, expected);
  EXPECT_TRUE(h.centroid.allFinite());
}

TEST(HumanSegmentation, EmptyOrHopelessFramesAreInvalidWithAReason) {
  const HumanSegment empty = segmentHuman(PointCloud{}, {0, 0, 1});
  EXPECT_FALSE(empty.valid);
  EXPECT_NE(empty.reason.find("no points"), std::string::npos) << empty.reason;
  EXPECT_TRUE(empty.indices.empty());

  // Only the floor: nothing above it.
  Scene floorOnly;
  for (double x = -2; x <= 2; x += 0.05)
    for (double y = -2; y <= 2; y += 0.05) add(floorOnly, x, y, 0.0);
  const HumanSegment bare = segmentHuman(floorOnly.cloud, {0, 0, 0.9});
  EXPECT_FALSE(bare.valid);
  EXPECT_FALSE(bare.reason.empty());

  // A handful of points: too few to be a person.
  Scene few = floorOnly;
  for (int k = 0; k < 6; ++k) add(few, 0.0, 0.0, 0.5 + 0.05 * k);
  const HumanSegment tiny = segmentHuman(few.cloud, {0, 0, 0.9});
  EXPECT_FALSE(tiny.valid);
  EXPECT_NE(tiny.reason.find("only 6 points"), std::string::npos) << tiny.reason;
  EXPECT_EQ(tiny.indices.size(), 6u);  // the best guess is still reported

  // A flat slab 0.2 m over the floor: too low for a standing or crouching person.
  Scene slab = floorOnly;
  boxSurface(slab, {-0.3, -0.3, 0.15}, {0.3, 0.3, 0.3}, 0.05, nullptr);
  const HumanSegment low = segmentHuman(slab.cloud, {0, 0, 0.9});
  EXPECT_FALSE(low.valid);
  EXPECT_NE(low.reason.find("height"), std::string::npos) << low.reason;

  // Nothing near the prediction at all.
  const HumanSegment far = segmentHuman(room().cloud, {50, 50, 1});
  EXPECT_FALSE(far.valid);
  EXPECT_FALSE(far.reason.empty());
}

TEST(HumanSegmentation, RangeScaledToleranceJoinsASparseBody) {
  // A body sampled every 0.2 m (a far, sparse scan): the fixed 0.12 m tolerance splits it into
  // single points, 6 m from the sensor the tolerance is 0.12 + 6 * 0.035 = 0.33 m.
  Scene s;
  for (double x = -2; x <= 2; x += 0.2)
    for (double y = -2; y <= 2; y += 0.2) add(s, x, y, 0.0);
  boxSurface(s, {-0.2, -0.2, 0.2}, {0.2, 0.2, 1.8}, 0.2, &s.person);
  const Eigen::Vector3d predicted(0, 0, 0.9), sensor(6, 0, 0.9);
  EXPECT_FALSE(segmentHuman(s.cloud, predicted).valid);
  const HumanSegment h = segmentHuman(s.cloud, predicted, {}, sensor);
  EXPECT_TRUE(h.valid) << h.reason;
  EXPECT_EQ(h.indices, s.person);
}

TEST(HumanSegmentation, EvaluateCountsAddedPoints) {
  const Scene s = room();
  HumanSegment h;
  h.indices = {s.person[0]};
  for (int k = 0; k < 20; ++k) h.added.emplace_back(0.f, 0.f, 0.2f + 0.08f * k);
  evaluateHumanSegment(s.cloud, {}, h);
  EXPECT_TRUE(h.valid) << h.reason;
  h.indices.push_back(std::uint32_t(s.cloud.size()));
  EXPECT_THROW(evaluateHumanSegment(s.cloud, {}, h), InvalidArgument);
}

TEST(HumanSegmentation, BadOptionsAndPredictionsAreRefused) {
  const Scene s = room();
  HumanSegmentationOptions o;
  o.cropRadius = 0;
  EXPECT_THROW(segmentHuman(s.cloud, {0, 0, 1}, o), InvalidArgument);
  o = {};
  o.minHeight = 3;  // above maxHeight
  EXPECT_THROW(segmentHuman(s.cloud, {0, 0, 1}, o), InvalidArgument);
  o = {};
  o.clusterTolerance = std::nan("");
  EXPECT_THROW(segmentHuman(s.cloud, {0, 0, 1}, o), InvalidArgument);
  EXPECT_THROW(segmentHuman(s.cloud, {std::nan(""), 0, 1}), InvalidArgument);
  EXPECT_THROW(segmentHuman(s.cloud, {0, 0, 1}, {}, Eigen::Vector3d(0, 0, INFINITY)),
               InvalidArgument);
}

}  // namespace
}  // namespace s4d::points

namespace s4d::points {
namespace {

// Degenerate inputs (duplicates, collinear rows, a few points) must give a result, not a crash:
// RANSAC on collinear samples is where PCL gets fragile.
TEST(HumanSegmentation, DegenerateCloudsNeverCrash) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.5f, 1.5f);
  for (int trial = 0; trial < 300; ++trial) {
    PointCloud c;
    const int kind = trial % 5;
    const int n = 1 + int(rng() % 200);
    for (int k = 0; k < n; ++k) {
      if (kind == 0) c.xyz.emplace_back(0.5f, 0.5f, 0.2f);                  // one point repeated
      if (kind == 1) c.xyz.emplace_back(u(rng), 0.3f, 0.1f);                // a horizontal line
      if (kind == 2) c.xyz.emplace_back(u(rng), u(rng), 0.0f);              // a floor only
      if (kind == 3) c.xyz.emplace_back(0.2f, 0.1f, 0.5f + 0.01f * k);      // a vertical line
      if (kind == 4) c.xyz.emplace_back(u(rng), u(rng), std::abs(u(rng)));  // random
    }
    const HumanSegment h = segmentHuman(c, {0, 0, 0.9});
    EXPECT_EQ(h.valid, h.reason.empty());
    for (const auto i : h.indices) ASSERT_LT(i, c.size());
  }
}

}  // namespace
}  // namespace s4d::points
