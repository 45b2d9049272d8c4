// Overlay maths on closed-form cases: camera pose of a LiDAR frame, distortion, the field of
// view guard, depth colours, mesh edges and back-face culling.
#include <gtest/gtest.h>

#include <cmath>

#include "core/overlay/overlay_mesh.h"
#include "core/overlay/overlay_primitives.h"
#include "core/overlay/overlay_projection.h"

namespace s4d::overlay {
namespace {

CameraIntrinsics testCamera() {
  CameraIntrinsics k;
  k.width = 1280, k.height = 720;
  k.fx = 800, k.fy = 790, k.cx = 640, k.cy = 360;
  k.dist = {-0.1, 0.02, 0.001, -0.002, 0.003};
  return k;
}

// LiDAR rotated 30 degrees about world Z at (1, 2, 3); lidar2cam turns LiDAR x (forward)
// into camera z.
TimedPose testLidarPose() {
  TimedPose p;
  p.translation = {1, 2, 3};
  p.rotation = Eigen::Quaterniond(0.9659258262890684, 0, 0, 0.2588190451025208);
  return p;
}

Eigen::Matrix4d testLidarToCamera() {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  m.block<3, 1>(0, 3) << 0.05, -0.1, 0.02;
  return m;
}

TEST(OverlayProjection, WorldPointLandsOnTheNumpyPixelWithDistortion) {
  // The world point is camera point (0.5, -0.25, 2); the pixel was computed with numpy
  // following FORMATS.md (world2lidar = R^T, -R^T t; OpenCV's 5-coefficient model).
  const OverlayCamera cam(testCamera(), worldToCamera(testLidarPose(), testLidarToCamera()));
  double depth = 0;
  const auto px = cam.project({2.939730299493188, 2.600288568297002, 3.15}, &depth);
  ASSERT_TRUE(px);
  EXPECT_NEAR(px->x(), 838.0872001648, 1e-6);
  EXPECT_NEAR(px->y(), 262.1944449186, 1e-6);
  EXPECT_NEAR(depth, 2.0, 1e-12);
}

TEST(OverlayProjection, PointsBehindOrFarOutsideTheViewAreDropped) {
  const OverlayCamera cam(testCamera(), Eigen::Isometry3d::Identity());
  EXPECT_FALSE(cam.project({0, 0, -1}));
  EXPECT_FALSE(cam.project({0, 0, 0}));
  // 80 degrees off axis: the distortion polynomial would fold it back onto the image.
  EXPECT_FALSE(cam.project({std::tan(80 * M_PI / 180), 0, 1}));
  EXPECT_TRUE(cam.project({0.1, 0.1, 1}));
  const auto centre = cam.project({0, 0, 5});
  ASSERT_TRUE(centre);
  EXPECT_NEAR(centre->x(), 640, 1e-9);
  EXPECT_NEAR(centre->y(), 360, 1e-9);
}

TEST(OverlayProjection, ProjectPointsKeepsThoseInsideAndColoursByDepth) {
  const OverlayCamera cam(testCamera(), Eigen::Isometry3d::Identity());
  std::vector<Eigen::Vector3f> pts = {{0, 0, 1},  {0, 0, 25}, {0, 0, -3},
                                      {50, 0, 1}, {0, 0, 13}, {NAN, 0, 1}};
  const auto out = projectPoints(cam, pts);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].colour, (Rgb{255, 0, 0}));  // near: red
  EXPECT_EQ(out[1].colour, (Rgb{0, 0, 255}));  // far: blue
  EXPECT_EQ(out[2].colour, (Rgb{0, 255, 0}));  // half way: green
  PointOverlayOptions thin;
  thin.maxPoints = 2;
  EXPECT_EQ(projectPoints(cam, std::vector<Eigen::Vector3f>(10, {0, 0, 2}), thin).size(), 2u);
}

TEST(OverlayMesh, EdgesAreUniqueAndBackFacesCulled) {
  // Two triangles sharing an edge: a square in the plane z = 2, wound counter-clockwise
  // as seen from the camera at the origin looking along +z (so it faces the camera)...
  VertexMatrix v(4, 3);
  v << -0.5, -0.5, 2, 0.5, -0.5, 2, 0.5, 0.5, 2, -0.5, 0.5, 2;
  FaceMatrix front(2, 3);
  front << 0, 2, 1, 0, 3, 2;
  const auto edges = meshEdges(front);
  EXPECT_EQ(edges.size(), 5u);
  const OverlayCamera cam(testCamera(), Eigen::Isometry3d::Identity());
  EXPECT_EQ(projectWireframe(cam, v, edges, {}).size(), 5u);
  EXPECT_EQ(projectFilledMesh(cam, v, front, {200, 200, 200}).size(), 2u);
  // ...and the same faces wound the other way face away: culled.
  FaceMatrix back(2, 3);
  back << 0, 1, 2, 0, 2, 3;
  EXPECT_TRUE(projectFilledMesh(cam, v, back, {200, 200, 200}).empty());
}

TEST(OverlayMesh, FilledTrianglesComeBackToFront) {
  VertexMatrix v(6, 3);
  v << -0.5, -0.5, 2, 0.5, -0.5, 2, 0, 0.5, 2,  // near
      -0.5, -0.5, 6, 0.5, -0.5, 6, 0, 0.5, 6;   // far
  FaceMatrix f(2, 3);
  f << 0, 2, 1, 3, 5, 4;
  const OverlayCamera cam(testCamera(), Eigen::Isometry3d::Identity());
  const auto tris = projectFilledMesh(cam, v, f, {200, 200, 200});
  ASSERT_EQ(tris.size(), 2u);
  // The far triangle is smaller on screen and painted first.
  const auto width = [](const Triangle2d& t) { return std::abs(t.p[2].x() - t.p[1].x()); };
  EXPECT_LT(width(tris[0]), width(tris[1]));
}

TEST(OverlayPrimitives, TrackColoursAreStableAndDistinct) {
  EXPECT_EQ(trackColour(3), trackColour(3));
  for (int id = 0; id < 12; ++id) EXPECT_FALSE(trackColour(id) == trackColour(id + 1)) << id;
  EXPECT_EQ(cocoBones().size(), 19u);
}

}  // namespace
}  // namespace s4d::overlay
