// Closed-form cases of the contact-based foot metrics: a planted foot does not skate, a
// planted foot sliding at a known speed skates at that speed, a foot 3 cm under a flat
// floor penetrates 3 cm, a swinging foot is not in contact, a riser beside a standing foot
// is not a penetration; a foot in a riser is as deep as it is into the riser, not below the
// step's top.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>

#include "core/base/error.h"
#include "core/body/body_parts.h"
#include "core/fit/foot_metrics.h"
#include "core/fit/map_floor.h"
#include "core/fit/mesh_floor.h"
#include "fit_test_helpers.h"

namespace s4d::fit {
namespace {

using testing::proceduralModel;
using testing::uprightPose;
using testing::VerticalDepth;

// Largest x of any foot vertex of the upright body at trans (0, 0, 0) (its toes' front).
double frontFootX() {
  const BodyModel& model = *proceduralModel();
  const BodyFrame b =
      evaluateFrame(model, shapeBody(model, {}), uprightPose(), Eigen::Vector3d::Zero(), true);
  const FootVertexSets feet = findFootVertices(model);
  double x = -std::numeric_limits<double>::infinity();
  for (const auto* set : {&feet.leftHeel, &feet.leftToe, &feet.rightHeel, &feet.rightToe})
    for (const int v : *set) x = std::max(x, double(b.vertices(v, 0)));
  return x;
}

// Height of the lowest foot vertex of the upright body at trans (0, 0, 0).
double lowestFootZ() {
  const BodyModel& model = *proceduralModel();
  const BodyFrame b =
      evaluateFrame(model, shapeBody(model, {}), uprightPose(), Eigen::Vector3d::Zero(), true);
  const FootVertexSets feet = findFootVertices(model);
  double z = std::numeric_limits<double>::infinity();
  for (const auto* set : {&feet.leftHeel, &feet.leftToe, &feet.rightHeel, &feet.rightToe})
    for (const int v : *set) z = std::min(z, b.vertices(v, 2));
  return z;
}

// A flat floor at height `z`, points every 2.5 cm over [-1, 2] x [-1, 1] (denser than a
// real scene map, which is about 10 cm apart).
std::vector<Eigen::Vector3f> floorPoints(double z) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = -40; i <= 80; ++i)
    for (int j = -40; j <= 40; ++j) pts.emplace_back(0.025f * i, 0.025f * j, float(z));
  return pts;
}

// n frames at 20 Hz, lowest foot vertex `clearance` above z = 0, moving along +x at `speed`.
SmplMotion motion(int n, double speed, double clearance) {
  SmplMotion m;
  const double z = clearance - lowestFootZ();
  for (int i = 0; i < n; ++i) {
    m.times.push_back(0.05 * i);
    m.poses.push_back(uprightPose());
    m.trans.emplace_back(speed * 0.05 * i, 0, z);
  }
  return m;
}

TEST(FootMetrics, PlantedFootDoesNotSkateNorPenetrate) {
  const MapFloor scene(floorPoints(0.0));
  const FootMetrics m = footMetrics(*proceduralModel(), motion(20, 0.0, 0.005), scene);
  EXPECT_EQ(m.contactPairs, 19 * 4);
  EXPECT_NEAR(m.skatingSpeed, 0.0, 1e-9);
  EXPECT_EQ(m.slidingFraction, 0.0);
  EXPECT_EQ(m.framesMeasured, 20);
  EXPECT_NEAR(m.penetrationMean, 0.0, 1e-9);
  EXPECT_EQ(m.penetratingFraction, 0.0);
}

TEST(FootMetrics, PlantedFootSlidingAtKnownSpeedSkatesAtThatSpeed) {
  const MapFloor scene(floorPoints(0.0));
  const SmplMotion planted = motion(20, 0.0, 0.005);
  const SmplMotion sliding = motion(20, 0.3, 0.005);
  const FootMetrics m = footMetrics(*proceduralModel(), sliding, scene, {}, &planted);
  EXPECT_EQ(m.contactPairs, 19 * 4);
  EXPECT_NEAR(m.skatingSpeed, 0.3, 1e-6);
  EXPECT_NEAR(m.skatingPerFrame, 0.015, 1e-7);
  EXPECT_EQ(m.slidingFraction, 1.0);  // 0.3 > slideSpeed 0.2
  // Judged by itself, a foot moving at 0.3 m/s is not planted: no contact at all.
  EXPECT_EQ(footMetrics(*proceduralModel(), sliding, scene).contactPairs, 0);
}

TEST(FootMetrics, SwingingFootHighAboveTheFloorIsNotInContact) {
  const MapFloor scene(floorPoints(0.0));
  const FootMetrics m = footMetrics(*proceduralModel(), motion(10, 0.0, 0.08), scene);
  EXPECT_EQ(m.contactPairs, 0);
  EXPECT_EQ(m.penetrationMean, 0.0);
}

TEST(FootMetrics, FootThreeCentimetresUnderAFlatFloorPenetratesThreeCentimetres) {
  const MapFloor scene(floorPoints(0.0));
  const FootMetrics m = footMetrics(*proceduralModel(), motion(10, 0.0, -0.03), scene);
  EXPECT_EQ(m.framesMeasured, 10);
  EXPECT_NEAR(m.penetrationMean, 0.03, 1e-4);
  EXPECT_NEAR(m.penetrationMax, 0.03, 1e-4);
  EXPECT_EQ(m.penetratingFraction, 1.0);  // deeper than 2 cm
  // Still in contact (within 5 cm of the surface, below it counts), still no skating.
  EXPECT_EQ(m.contactPairs, 9 * 4);
  EXPECT_NEAR(m.skatingSpeed, 0.0, 1e-9);
}

TEST(FootMetrics, RiserBesideAStandingFootIsNotAPenetration) {
  // The floor at z = 0 and a 17 cm step rising 2 cm beyond the body's largest x.
  std::vector<Eigen::Vector3f> pts = floorPoints(0.0);
  const BodyModel& model = *proceduralModel();
  const SmplMotion m = motion(5, 0.0, 0.005);
  const BodyFrame b = evaluateFrame(model, shapeBody(model, {}), m.poses[0], m.trans[0], true);
  const double front = b.vertices.col(0).maxCoeff();
  std::vector<Eigen::Vector3f> step;
  for (const auto& p : pts)
    if (p.x() > front + 0.02) step.emplace_back(p.x(), p.y(), 0.17f);
  pts.erase(std::remove_if(pts.begin(), pts.end(),
                           [&](const Eigen::Vector3f& p) { return p.x() > front + 0.02; }),
            pts.end());
  pts.insert(pts.end(), step.begin(), step.end());
  for (int k = 0; k <= 17; ++k)  // the riser, every 1 cm up, 2.5 cm across
    for (int j = -40; j <= 40; ++j) pts.emplace_back(float(front + 0.02), 0.025f * j, 0.01f * k);
  const FootMetrics f = footMetrics(model, m, MapFloor(pts));
  EXPECT_LT(f.penetrationMean, 0.01);
}

TEST(FootMetrics, ReferenceOfAnotherLengthIsRefused) {
  const MapFloor scene(floorPoints(0.0));
  const SmplMotion a = motion(10, 0.0, 0.0), b = motion(9, 0.0, 0.0);
  EXPECT_THROW(footMetrics(*proceduralModel(), a, scene, {}, &b), InvalidArgument);
  SmplMotion bad = a;
  bad.times.pop_back();
  EXPECT_THROW(footMetrics(*proceduralModel(), bad, scene), InvalidArgument);
}

TEST(MapFloor, LevelUnderTheQueryAndNothingWhereTheMapIsEmpty) {
  std::vector<Eigen::Vector3f> pts = floorPoints(0.0);
  for (int i = 0; i < 10; ++i) pts.emplace_back(0.5f, 0.0f, 0.5f);  // far above: ignored
  pts.emplace_back(0.0f, 0.0f, 0.02f);                              // one stray return
  const MapFloor surface(pts);
  ASSERT_TRUE(surface.at({0.0, 0.0, 0.10}));
  EXPECT_NEAR(*surface.at({0.0, 0.0, 0.10}), 0.0, 1e-6);
  EXPECT_NEAR(*surface.at({0.5, 0.0, 0.01}), 0.0, 1e-6);  // 0.5 m above is beyond maxAbove
  EXPECT_FALSE(surface.at({5.0, 0.0, 0.0}));
  EXPECT_FALSE(surface.at({0.0, 0.0, std::nan("")}));
}

// An axis-aligned box as 12 outward-wound triangles.
void addBox(TriangleMesh& mesh, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
  for (int k = 0; k < 8; ++k)
    mesh.vertices.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(),
                               k & 4 ? hi.z() : lo.z());
  // Quads (corner bits), counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.faces.push_back({base + q[0], base + q[1], base + q[2]});
    mesh.faces.push_back({base + q[0], base + q[2], base + q[3]});
  }
}

// The generator's kind of scene: a 20 cm ground slab (top z = 0) and two stair steps as
// overlapping boxes (the second from x = 1, 0.17 high; the first from x = 1.3, 0.34 high).
TriangleMesh stairsMesh() {
  TriangleMesh m;
  addBox(m, {-3, -3, -0.2f}, {3, 3, 0});
  addBox(m, {1.0f, -1, 0}, {2, 1, 0.17f});
  addBox(m, {1.3f, -1, 0}, {2, 1, 0.34f});
  return m;
}

TEST(MeshFloor, GroundTreadsAndSunkPoints) {
  const MeshFloor floor(stairsMesh());
  const auto at = [&](double x, double y, double z) { return floor.at({x, y, z}); };
  EXPECT_NEAR(*at(0.1, 0.2, 0.01), 0.0, 1e-6);    // standing on the ground
  EXPECT_NEAR(*at(0.1, 0.2, -0.03), 0.0, 1e-6);   // 3 cm into the ground: its floor is 0
  EXPECT_NEAR(*at(0.98, 0.2, 0.01), 0.0, 1e-6);   // beside the first riser: still the ground
  EXPECT_NEAR(*at(1.02, 0.2, 0.18), 0.17, 1e-6);  // on the first tread
  EXPECT_NEAR(*at(1.02, 0.2, 0.14), 0.17, 1e-6);  // 3 cm into it
  EXPECT_NEAR(*at(1.5, 0.2, 0.30), 0.34, 1e-6);   // 4 cm into the second (inner faces too)
  EXPECT_NEAR(*at(1.5, 0.2, 0.40), 0.34, 1e-6);
  EXPECT_FALSE(at(5.0, 0.0, 0.0));  // off the mesh
  EXPECT_FALSE(at(0.0, 0.0, std::nan("")));
  TriangleMesh bad = stairsMesh();
  bad.faces.push_back({0, 1, 999});
  EXPECT_THROW(MeshFloor{bad}, InvalidArgument);
}

TEST(FootMetrics, OnAMeshFloorAFootSunkIntoATreadPenetratesByItsDepth) {
  // The upright body's lowest vertex 3 cm under the first tread (z = 0.17), its feet well
  // inside the tread (x from 1.0 to 2.0 around the body at x = 1.5).
  TriangleMesh m;
  addBox(m, {-3, -3, -0.2f}, {3, 3, 0});
  addBox(m, {0.5f, -1, 0}, {2.5f, 1, 0.17f});
  SmplMotion sunk = motion(6, 0.0, 0.17 - 0.03);
  for (auto& t : sunk.trans) t.x() += 1.5;
  const FootMetrics f = footMetrics(*proceduralModel(), sunk, MeshFloor(m));
  EXPECT_NEAR(f.penetrationMean, 0.03, 1e-6);
  EXPECT_EQ(f.penetratingFraction, 1.0);
  EXPECT_EQ(f.contactPairs, 5 * 4);
}

TEST(MeshFloor, DepthIsToTheNearestBareSurfaceOfTheSolid) {
  const MeshFloor floor(stairsMesh());
  const VerticalDepth vertical(floor);
  const auto depth = [&](double x, double y, double z) { return floor.depth({x, y, z}); };
  EXPECT_NEAR(*depth(0.1, 0.2, -0.01), 0.01, 1e-6);  // 1 cm under the ground
  EXPECT_EQ(*depth(0.1, 0.2, 0.01), 0.0);            // above it
  // Beside the first riser, below the tread's height: outside the step.
  EXPECT_EQ(*depth(0.98, 0.2, 0.10), 0.0);
  // 5 mm into the riser, 7 cm below the tread: 5 mm deep (straight down read 7 cm).
  EXPECT_NEAR(*depth(1.005, 0.2, 0.10), 0.005, 1e-6);
  EXPECT_NEAR(*vertical.depth({1.005, 0.2, 0.10}), 0.07, 1e-6);
  EXPECT_NEAR(*depth(1.5, 0.2, 0.30), 0.04, 1e-6);  // 4 cm under the second tread
  // 2 cm into the second riser and 1 cm below the first tread: the faces there are inner
  // (the first tread runs on under the second step), the nearest bare point is the corner.
  EXPECT_NEAR(*depth(1.32, 0.2, 0.16), std::hypot(0.02, 0.01), 1e-6);
  // Inside both steps 5 cm above the ground (whose top and the steps' bottoms are inner):
  // the nearest bare surface is the corner at the second riser's foot, (1.3, 0.17), nearer
  // than the ground slab's underside (25 cm).
  EXPECT_NEAR(*depth(1.45, 0.2, 0.05), std::hypot(0.15, 0.12), 1e-6);
  EXPECT_TRUE(floor.inside({0.1, 0.2, -0.1}));
  EXPECT_FALSE(floor.inside({0.1, 0.2, 0.1}));
  EXPECT_TRUE(floor.inside({1.5, 0.2, 0.2}));
  EXPECT_FALSE(floor.inside({1.5, 0.2, 0.35}));
  EXPECT_FALSE(depth(5.0, 0.0, 0.0));  // off the mesh
  EXPECT_FALSE(depth(0.0, 0.0, std::nan("")));
}

TEST(MeshFloor, DeeperThanTheSearchReadsTheSearchRadius) {
  TriangleMesh m;
  addBox(m, {-3, -3, -2}, {3, 3, 0});
  MeshFloorOptions o;
  o.maxDepth = 0.25;
  const MeshFloor floor(m, o);
  EXPECT_NEAR(*floor.depth({0, 0, -0.2}), 0.2, 1e-6);
  EXPECT_EQ(*floor.depth({0, 0, -1.0}), 0.25);
  o.maxDepth = 0;
  EXPECT_THROW(MeshFloor(m, o), InvalidArgument);
}

// The upright body's soles against a step whose riser stands just beyond its toes, or 5 mm
// behind their front, with the feet 2 cm above the ground.
TEST(FootMetrics, ARiserBesideTheToesIsNoPenetrationAndToesInItAreAsDeepAsTheyGoIn) {
  const auto withStep = [](double riserX) {
    TriangleMesh m;
    addBox(m, {-3, -3, -0.2f}, {3, 3, 0});
    addBox(m, {float(riserX), -1, 0}, {2.5f, 1, 0.17f});
    return m;
  };
  const SmplMotion still = motion(4, 0.0, 0.02);
  const double front = frontFootX();
  const FootMetrics beside =
      footMetrics(*proceduralModel(), still, MeshFloor(withStep(front + 0.01)));
  EXPECT_EQ(beside.penetrationMax, 0.0);
  EXPECT_EQ(beside.framesMeasured, 4);
  const MeshFloor into(withStep(front - 0.005));
  const FootMetrics in = footMetrics(*proceduralModel(), still, into);
  EXPECT_NEAR(in.penetrationMax, 0.005, 1e-4);  // float vertices
  EXPECT_NEAR(in.penetrationMean, 0.005, 1e-4);
  // Straight down from the tread it read about 15 cm.
  EXPECT_GT(footMetrics(*proceduralModel(), still, VerticalDepth(into)).penetrationMax, 0.1);
}

TEST(FootMetrics, OnAMeshFloorASoleOneCentimetreUnderTheGroundReadsTenMillimetres) {
  TriangleMesh m;
  addBox(m, {-3, -3, -0.2f}, {3, 3, 0});
  const FootMetrics f = footMetrics(*proceduralModel(), motion(5, 0.0, -0.01), MeshFloor(m));
  EXPECT_NEAR(f.penetrationMean, 0.010, 1e-6);
  EXPECT_NEAR(f.penetrationMax, 0.010, 1e-6);
  EXPECT_EQ(f.penetratingFraction, 0.0);  // under the 2 cm of a penetrating frame
}

}  // namespace
}  // namespace s4d::fit
