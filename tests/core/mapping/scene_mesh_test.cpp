// TSDF mesh: a plane seen from above meshes to that plane with normals towards the sensor;
// the generated scene's mesh lies within about a voxel of the true surfaces.

#include <gtest/gtest.h>

#include <cmath>

#include "core/mapping/scene_mesh.h"
#include "core/mapping/tsdf_volume.h"
#include "scene_truth.h"
#include "synth_fixture.h"
#include "test_support.h"

namespace s4d::mapping {
namespace {

namespace fs = std::filesystem;

TEST(TsdfVolume, PlaneFromAboveMeshesToThePlaneFacingTheSensor) {
  TsdfOptions o;
  o.voxelSize = 0.1;
  o.minWeight = 1;
  TsdfVolume volume(o);
  PointCloud plane;
  for (double x = -2; x <= 2; x += 0.02)
    for (double y = -2; y <= 2; y += 0.02) plane.xyz.emplace_back(float(x), float(y), 0.23f);
  for (const Eigen::Vector3d sensor :
       {Eigen::Vector3d(0.3, 0.1, 2.0), Eigen::Vector3d(-0.5, 0.4, 1.7)})
    volume.integrate(sensor, plane);
  NullJobContext job;
  const TriangleMesh mesh = volume.extractMesh(job);
  ASSERT_GT(mesh.faces.size(), 500u);
  ASSERT_TRUE(mesh.indicesValid());
  // Inside the plane the zero crossing is exact to interpolation; near its border the
  // samples see rays from one side only.
  double worstInside = 0, worst = 0;
  for (const auto& v : mesh.vertices) {
    const double e = std::abs(double(v.z()) - 0.23);
    worst = std::max(worst, e);
    if (std::abs(v.x()) < 1.5 && std::abs(v.y()) < 1.5) worstInside = std::max(worstInside, e);
  }
  EXPECT_LT(worstInside, 0.01);
  EXPECT_LT(worst, 0.05);
  std::size_t up = 0;
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3f n = (mesh.vertices[f[1]] - mesh.vertices[f[0]])
                                  .cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]);
    up += n.z() > 0;
  }
  EXPECT_EQ(up, mesh.faces.size());
  // Shared edges: far fewer vertices than 3 per face.
  EXPECT_LT(mesh.vertices.size(), mesh.faces.size());
}

TEST(SceneMesh, VerticesLieOnTheTrueSurfacesAndRoundTripThroughPly) {
  const fs::path& seq = test::lightSequence();
  const MapInput input = openSequenceMapInput(seq);
  NullJobContext job;
  SceneMapOptions mapOptions;
  mapOptions.voxelSize = 0.1;
  mapOptions.frameStride = 2;
  std::unique_ptr<SceneMapBuilder> builder;
  buildSceneMap(input, mapOptions, job, &builder);
  SceneMeshOptions o;
  o.tsdf.voxelSize = 0.1;
  o.frameStride = 2;
  SceneMeshStats stats;
  const TriangleMesh mesh = buildSceneMesh(input, *builder, o, job, &stats);
  ASSERT_GT(mesh.faces.size(), 5000u);
  ASSERT_TRUE(mesh.indicesValid());
  const test::SceneSurface surface(seq / "ground_truth" / "scene_mesh.ply");
  std::size_t near = 0;
  for (const auto& v : mesh.vertices) near += surface.distance(v.cast<double>()) < 0.1;
  std::cout << "mesh: " << mesh.vertices.size() << " vertices " << mesh.faces.size()
            << " faces, within one voxel " << double(near) / mesh.vertices.size() << ", "
            << stats.seconds << " s\n";
  EXPECT_GT(double(near), 0.97 * mesh.vertices.size());

  s4d::test::TempDir dir("mesh_ply");
  writeMeshPly(dir / "mesh.ply", mesh);
  const TriangleMesh back = readMeshPly(dir / "mesh.ply");
  ASSERT_EQ(back.vertices.size(), mesh.vertices.size());
  ASSERT_EQ(back.faces.size(), mesh.faces.size());
  EXPECT_EQ(back.faces[17], mesh.faces[17]);
  EXPECT_EQ(back.vertices[5], mesh.vertices[5]);
}

}  // namespace
}  // namespace s4d::mapping
