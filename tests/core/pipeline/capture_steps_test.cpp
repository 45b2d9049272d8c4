// The raw-capture steps the Capture menu and the headless commands share: a scene map of a
// flat floor seen from three poses, BVH to npz on the real MocapBank file, HOG detection on
// a real pedestrian video; outputs land where the sequence discovery finds them; existing
// outputs, cancelled jobs and corrupt inputs write nothing.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/base/error.h"
#include "core/formats/bvh.h"
#include "core/formats/mot_text.h"
#include "core/formats/trajectory_io.h"
#include "core/mocap/bvh_to_smpl.h"
#include "core/pipeline/capture_steps.h"
#include "core/pointcloud/pcd.h"
#include "core/sequence/sequence_layout.h"
#include "test_support.h"

namespace s4d::pipeline {
namespace {

namespace fs = std::filesystem;

// A 6 m x 6 m floor (z = 0, 2 cm grid) seen from 1.5 m above three points along x.
fs::path floorSequence(const fs::path& root) {
  const fs::path seq = root / "seq003_floor";
  fs::create_directories(seq / "lidar_data" / "lidar_frames_rot");
  Trajectory traj;
  for (int i = 0; i < 3; ++i) {
    TimedPose p;
    p.time = 1000.0 + 0.05 * i;
    p.frameId = i;
    p.translation = {0.2 * i, 0, 1.5};
    traj.push_back(p);
    PointCloud c;
    for (int x = -150; x < 150; ++x)
      for (int y = -150; y < 150; ++y) c.xyz.emplace_back(0.02f * x, 0.02f * y, 0.0f);
    char name[32];
    std::snprintf(name, sizeof name, "%.3f", p.time);
    std::string n = name;
    n[n.find('.')] = '_';
    writePcd(seq / "lidar_data" / "lidar_frames_rot" / (n + ".pcd"), c);
  }
  writeSloperTrajectory(seq / "lidar_data" / "lidar_trajectory.txt", traj);
  return seq;
}

TEST(CaptureSteps, SceneMapOfAFloorIsTheFloor) {
  test::TempDir dir("capture_map");
  const fs::path seq = floorSequence(dir.path());
  MapBuildRequest r;
  r.sequence = seq;
  r.map.voxelSize = 0.1;
  r.map.carve = false;  // grazing rays carve the far floor; carving is scene_map_test's subject
  r.mesh = true;
  r.meshOptions.tsdf.voxelSize = 0.1;
  NullJobContext job;
  const MapBuildOutcome o = buildSceneMapFiles(r, job);
  EXPECT_EQ(o.map, seq / "lidar_data" / "seq003_floor_map.pcd");
  EXPECT_EQ(o.mesh, seq / "lidar_data" / "seq003_floor_mesh.ply");
  EXPECT_EQ(o.frames, 3u);
  const PointCloud map = readPcd(o.map).cloud;
  EXPECT_EQ(map.size(), o.points);
  // 60 x 60 voxels of 0.1 m, give or take the border voxels.
  EXPECT_GT(map.size(), 3000u);
  EXPECT_LT(map.size(), 3900u);
  for (const auto& p : map.xyz) ASSERT_LT(std::abs(p.z()), 0.051f);
  EXPECT_TRUE(fs::exists(o.mesh));
  EXPECT_EQ(discoverSequence(seq).sceneMap, o.map);  // the studio finds it

  // An existing output is kept unless overwriting was asked for.
  EXPECT_THROW(buildSceneMapFiles(r, job), InvalidArgument);
  // A cancelled build writes nothing.
  fs::remove(o.map);
  fs::remove(o.mesh);
  CancellableJobContext cancelled;
  cancelled.cancel();
  EXPECT_THROW(buildSceneMapFiles(r, cancelled), Cancelled);
  EXPECT_FALSE(fs::exists(o.map));
  EXPECT_FALSE(fs::exists(o.mesh));
}

// Frames 1 and 2 as bad odometry left them: poses and points 0.3 m too high (a map voxel needs
// hits in two frames). Their accepted refined poses (0.3 m lower) bring their points back
// onto the floor in the map; a proposal that is not accepted changes nothing.
TEST(CaptureSteps, SceneMapTakesTheAcceptedRefinedPoses) {
  test::TempDir dir("capture_map_refined");
  const fs::path seq = floorSequence(dir.path());
  const fs::path trajFile = seq / "lidar_data" / "lidar_trajectory.txt";
  Trajectory traj = readSloperTrajectory(trajFile);
  std::vector<mapping::RefinedPose> refined;
  for (const char* stem : {"1000_050", "1000_100"}) {
    const std::size_t i = refined.size() + 1;
    traj[i].translation.z() += 0.3;
    const fs::path frame = seq / "lidar_data" / "lidar_frames_rot" / (std::string(stem) + ".pcd");
    ASSERT_TRUE(fs::exists(frame)) << frame;
    PointCloud lifted = readPcd(frame).cloud;
    for (auto& p : lifted.xyz) p.z() += 0.3f;
    writePcd(frame, lifted);
    mapping::RefinedPose fix;
    fix.frame = i;
    fix.pose = traj[i];
    fix.pose.translation.z() -= 0.3;
    fix.accepted = true;
    refined.push_back(fix);
  }
  writeSloperTrajectory(trajFile, traj);

  MapBuildRequest r;
  r.sequence = seq;
  r.map.voxelSize = 0.1;
  r.map.carve = false;
  r.out = dir.path() / "unrefined.pcd";
  NullJobContext job;
  const auto highest = [](const fs::path& map) {
    float z = -1e9f;
    for (const auto& p : readPcd(map).cloud.xyz) z = std::max(z, p.z());
    return z;
  };
  EXPECT_EQ(buildSceneMapFiles(r, job).refinedFrames, 0u);
  EXPECT_GT(highest(r.out), 0.25f);  // the lifted frames' floor

  mapping::RefinedPose proposal = refined[0];
  proposal.frame = 0;
  proposal.accepted = false;
  proposal.pose.translation.z() += 5;
  refined.push_back(proposal);
  r.refined = refined;
  r.out = dir.path() / "refined.pcd";
  EXPECT_EQ(buildSceneMapFiles(r, job).refinedFrames, 2u);
  EXPECT_LT(highest(r.out), 0.051f);
}

TEST(CaptureSteps, MapOfAFolderWithoutTrajectoryNamesTheFile) {
  test::TempDir dir("capture_map_bad");
  const fs::path seq = floorSequence(dir.path());
  fs::remove(seq / "lidar_data" / "lidar_trajectory.txt");
  MapBuildRequest r;
  r.sequence = seq;
  NullJobContext job;
  try {
    buildSceneMapFiles(r, job);
    FAIL() << "a map without a trajectory";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("lidar_trajectory.txt"), std::string::npos) << e.what();
  }
}

TEST(CaptureSteps, BvhToNpzOnTheRealMocapBankFile) {
  test::TempDir dir("capture_bvh");
  const fs::path bvh = test::sharedTestData() / "bvh" / "mocapbank_test.bvh";
  BvhConvertRequest r;
  r.bvh = bvh;
  r.out = dir.path() / "seq_second.npz";
  NullJobContext job;
  const BvhConvertOutcome o = convertBvhToFile(r, job);
  const BvhMotion motion = readBvh(bvh);
  const SmplMotion back = mocap::readSmplMotionNpz(r.out);
  EXPECT_EQ(back.size(), std::size_t(motion.frameCount));
  EXPECT_NEAR(back.framerate, 1.0 / motion.frameTime, 1e-6);
  ASSERT_EQ(back.size(), o.result.motion.size());
  for (int k = 0; k < 72; ++k) EXPECT_NEAR(back.poses[5][k], o.result.motion.poses[5][k], 1e-6);
  EXPECT_FALSE(o.sourceJoints[0].empty());  // the pelvis is driven
  EXPECT_EQ(defaultMotionPath("/x/mocap_data/seq_second.bvh"),
            fs::path("/x/mocap_data/seq_second.npz"));
  EXPECT_THROW(convertBvhToFile(r, job), InvalidArgument);  // exists

  // A truncated BVH is a FormatError naming it, and nothing is written.
  const fs::path cut = dir.path() / "cut.bvh";
  {
    std::ifstream in(bvh);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(cut) << text.substr(0, text.size() / 50);
  }
  BvhConvertRequest bad;
  bad.bvh = cut;
  try {
    convertBvhToFile(bad, job);
    FAIL() << "a truncated BVH was converted";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("cut.bvh"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir.path() / "cut.npz"));
}

TEST(CaptureSteps, DetectsThePedestrianAndWritesWhereTheTrackerLooks) {
  test::TempDir dir("capture_detect");
  const fs::path seq = dir.path() / "seq004_walk";
  fs::create_directories(seq / "rgb_data");
  fs::copy_file(test::sharedTestData() / "video" / "mmhuman3d_single_person_demo.mp4",
                seq / "rgb_data" / "seq004_walk.MP4");
  DetectRequest r;
  r.sequence = seq;
  r.run.stride = 10;
  NullJobContext job;
  const DetectOutcome o = detectPeopleToFile(r, job);
  EXPECT_EQ(o.out, seq / "seq004_walk_detections_hog_mot.txt");
  EXPECT_EQ(o.detector, "hog");
  EXPECT_GE(o.imageScale, 0.5);
  EXPECT_LE(o.imageScale, 3.0);
  const auto read = readMot(o.out);
  EXPECT_EQ(read.size(), o.result.detections.size());
  EXPECT_GT(read.size(), 0u);
  EXPECT_EQ(discoverSequence(seq).detectionsMot, o.out);

  const fs::path noVideo = dir.path() / "seq_novideo";
  fs::create_directories(noVideo);
  r.sequence = noVideo;
  EXPECT_THROW(detectPeopleToFile(r, job), FormatError);
}

}  // namespace
}  // namespace s4d::pipeline
