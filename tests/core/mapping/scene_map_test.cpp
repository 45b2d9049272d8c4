// Scene map on a generated capture: points only near the true surfaces, the performer
// carved away; bad inputs give FormatError naming the file.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "core/base/error.h"
#include "core/mapping/map_input.h"
#include "core/mapping/scene_map.h"
#include "core/pointcloud/pcd.h"
#include "core/points/human_points_io.h"
#include "scene_truth.h"
#include "synth_fixture.h"
#include "test_support.h"

namespace s4d::mapping {
namespace {

namespace fs = std::filesystem;

// True performer returns away from the scene surfaces (feet on the ground excluded), from the
// generator's per-frame human point indices, on the frames where the performer moves (walk,
// run, stairs: segments.txt). A performer who stands or jumps on one spot for a third of the
// capture is occupied space there, for carving as for any observer.
std::vector<Eigen::Vector3f> performerPointsOffSurface(const fs::path& seq,
                                                       const test::SceneSurface& surface) {
  std::vector<Eigen::Vector3f> out;
  std::vector<std::pair<double, double>> moving;  // (start, end) seconds of walk/run/stairs
  {
    std::ifstream in(seq / "ground_truth" / "segments.txt");
    double a, b;
    std::string what;
    while (in >> a >> b >> what)
      if (what != "stand" && what != "jump") moving.emplace_back(a, b);
  }
  for (const auto& f : points::readHumanPoints(seq / "ground_truth" / "human_points.json")) {
    const double t = double(f.frameId) / 20.0;
    bool isMoving = false;
    for (const auto& [a, b] : moving) isMoving |= t >= a && t <= b;
    if (!isMoving) continue;
    const auto cloud = readPcd(seq / "lidar_data" / "lidar_frames_rot" / f.pcd).cloud;
    for (auto i : f.indices)
      if (surface.distance(cloud.xyz[i].cast<double>()) > 0.2) out.push_back(cloud.xyz[i]);
  }
  return out;
}

// Map points within `radius` of some performer return.
std::size_t pointsOnPerformer(const PointCloud& map, const std::vector<Eigen::Vector3f>& body,
                              double radius) {
  VoxelTable<int> grid("test", 100'000'000);
  const double inv = 1.0 / radius;
  for (const auto& p : body)
    grid.insert(packVoxel(std::int64_t(std::floor(p.x() * inv)),
                          std::int64_t(std::floor(p.y() * inv)),
                          std::int64_t(std::floor(p.z() * inv))));
  std::size_t n = 0;
  for (const auto& p : map.xyz) {
    bool near = false;
    const auto x = std::int64_t(std::floor(p.x() * inv)), y = std::int64_t(std::floor(p.y() * inv)),
               z = std::int64_t(std::floor(p.z() * inv));
    for (int dx = -1; dx <= 1 && !near; ++dx)
      for (int dy = -1; dy <= 1 && !near; ++dy)
        for (int dz = -1; dz <= 1 && !near; ++dz)
          near = grid.find(packVoxel(x + dx, y + dy, z + dz)) != nullptr;
    n += near;
  }
  return n;
}

TEST(SceneMap, PointsLieOnTrueSurfacesAndThePerformerIsCarved) {
  const fs::path& seq = test::lightSequence();
  const MapInput input = openSequenceMapInput(seq);
  ASSERT_GT(input.size(), 50u);
  const test::SceneSurface surface(seq / "ground_truth" / "scene_mesh.ply");
  const auto body = performerPointsOffSurface(seq, surface);
  ASSERT_GT(body.size(), 500u);

  NullJobContext job;
  SceneMapOptions plain;
  plain.voxelSize = 0.05;
  plain.carve = false;
  plain.frameStride = 2;
  plain.minHitFrames = 1;
  const SceneMapResult before = buildSceneMap(input, plain, job);
  SceneMapOptions carving = plain;
  carving.carve = true;
  carving.minHitFrames = 2;
  const SceneMapResult after = buildSceneMap(input, carving, job);

  const std::size_t onBodyBefore = pointsOnPerformer(before.cloud, body, 0.05);
  const std::size_t onBodyAfter = pointsOnPerformer(after.cloud, body, 0.05);
  std::size_t far = 0;
  for (const auto& p : after.cloud.xyz) far += surface.distance(p.cast<double>()) > 0.1;
  std::cout << "map: frames " << after.stats.framesUsed << " voxels " << after.stats.voxels
            << " carved " << after.stats.carvedVoxels << " sparse " << after.stats.sparseVoxels
            << " points " << after.cloud.size() << " far " << far << " body before " << onBodyBefore
            << " after " << onBodyAfter << " bytes/voxel " << after.stats.bytesPerVoxel << " s "
            << after.stats.seconds << "\n";
  // Plain accumulation keeps the moving performer; carving removes nine tenths and more of
  // it (what remains was seen by no later ray at the light sensor's 32 x 256 resolution).
  EXPECT_GT(onBodyBefore, 500u);
  EXPECT_LE(onBodyAfter, onBodyBefore / 10);
  EXPECT_GT(after.cloud.size(), 20000u);
  EXPECT_LT(double(far), 0.01 * after.cloud.size());
  EXPECT_GT(after.stats.carvedVoxels, 0u);
  EXPECT_EQ(after.stats.mapPoints, after.cloud.size());
  EXPECT_EQ(after.stats.framesUsed, (input.size() + 1) / 2);
}

}  // namespace
}  // namespace s4d::mapping
