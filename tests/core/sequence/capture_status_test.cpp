// The hints a raw capture gets: what is missing and which capture step makes it.

#include <gtest/gtest.h>

#include <fstream>

#include "core/sequence/capture_status.h"
#include "core/sequence/sequence_layout.h"
#include "test_support.h"

namespace s4d {
namespace {

namespace fs = std::filesystem;

void touch(const fs::path& p) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "x";
}

std::vector<CaptureStep> steps(const std::vector<CaptureHint>& hints) {
  std::vector<CaptureStep> s;
  for (const auto& h : hints) s.push_back(h.step);
  return s;
}

TEST(CaptureStatus, RawCaptureGetsEveryStepInPipelineOrder) {
  test::TempDir dir("capture_status");
  const fs::path seq = dir.path() / "seq007_raw";
  fs::create_directories(seq / "lidar_data" / "lidar_frames_rot");
  touch(seq / "lidar_data" / "lidar_trajectory.txt");
  touch(seq / "rgb_data" / "seq007_raw.MP4");
  touch(seq / "mocap_data" / "seq007_raw_second.bvh");
  SequenceLayout l = discoverSequence(seq);
  EXPECT_TRUE(isRawCapture(l));
  auto hints = captureHints(l);
  EXPECT_EQ(steps(hints),
            (std::vector<CaptureStep>{CaptureStep::BuildSceneMap, CaptureStep::DetectPeople,
                                      CaptureStep::ConvertBvh, CaptureStep::WriteLabels}));
  for (const auto& h : hints) {
    EXPECT_EQ(h.runnable, h.step != CaptureStep::WriteLabels) << h.missing;  // needs the npz
    EXPECT_NE(h.remedy.find("Capture >"), std::string::npos) << h.remedy;
  }

  // What the steps write is found again, and its hint goes.
  touch(seq / "lidar_data" / "seq007_raw_map.pcd");
  touch(seq / "seq007_raw_detections_hog_mot.txt");
  touch(seq / "mocap_data" / "seq007_raw_second.npz");
  l = discoverSequence(seq);
  hints = captureHints(l);
  ASSERT_EQ(hints.size(), 1u);
  EXPECT_EQ(hints[0].step, CaptureStep::WriteLabels);
  EXPECT_TRUE(hints[0].runnable);
  EXPECT_NE(hints[0].remedy.find("Capture > Write labels"), std::string::npos);
  touch(seq / "seq007_raw_labels.pkl");
  EXPECT_TRUE(captureHints(discoverSequence(seq)).empty());
  EXPECT_EQ(l.sceneMap.filename(), "seq007_raw_map.pcd");
  EXPECT_EQ(l.detectionsMot.filename(), "seq007_raw_detections_hog_mot.txt");
  EXPECT_EQ(l.imuNpz.filename(), "seq007_raw_second.npz");
}

TEST(CaptureStatus, MissingInputsMakeStepsNotRunnable) {
  test::TempDir dir("capture_status_inputs");
  const fs::path seq = dir.path() / "empty_seq";
  fs::create_directories(seq);
  const auto hints = captureHints(discoverSequence(seq));
  ASSERT_EQ(hints.size(), 4u);
  for (const auto& h : hints) EXPECT_FALSE(h.runnable) << h.missing;
  EXPECT_NE(hints[0].remedy.find("lidar_trajectory.txt"), std::string::npos);
  EXPECT_NE(hints[1].remedy.find("video"), std::string::npos);
  EXPECT_NE(hints[2].remedy.find("BVH"), std::string::npos);
  EXPECT_NE(hints[3].remedy.find("lidar_trajectory.txt"), std::string::npos);
}

TEST(CaptureStatus, LabelledSequenceNeedsNoDetectionsOrMotion) {
  test::TempDir dir("capture_status_labels");
  const fs::path seq = dir.path() / "seq002";
  touch(seq / "seq002_labels.pkl");
  touch(seq / "lidar_data" / "seq002_100frames.ply");
  const SequenceLayout l = discoverSequence(seq);
  EXPECT_FALSE(isRawCapture(l));
  EXPECT_TRUE(captureHints(l).empty());
}

// The mesh `map --mesh` writes sits beside the map in lidar_data/ and sorts before it here
// ("a_mesh.ply" < "scene.pcd"): discovery must still take the map, never the mesh.
TEST(SequenceLayout, TheSceneMeshIsNeverTakenForTheSceneMap) {
  test::TempDir dir("layout_mesh");
  const fs::path lidar = dir / "seq" / "lidar_data";
  fs::create_directories(lidar);
  std::ofstream(lidar / "a_mesh.ply") << "ply\n";
  EXPECT_TRUE(discoverSequence(dir / "seq").sceneMap.empty());
  std::ofstream(lidar / "scene.pcd") << "# .PCD\n";
  EXPECT_EQ(discoverSequence(dir / "seq").sceneMap.filename(), "scene.pcd");
}

// Raw exports often put the timed PCD frames directly in lidar_data/ beside the trajectory
// and the map: those are the frames, and the map is still the map.
TEST(SequenceLayout, TimedPcdsDirectlyInLidarDataAreTheFrames) {
  test::TempDir dir("layout_flat");
  const fs::path seq = dir.path() / "seq008_flat";
  touch(seq / "lidar_data" / "1634710215_123.pcd");
  touch(seq / "lidar_data" / "1634710215_173.pcd");
  touch(seq / "lidar_data" / "lidar_trajectory.txt");
  SequenceLayout l = discoverSequence(seq);
  EXPECT_EQ(l.lidarFramesDir, l.root / "lidar_data");
  EXPECT_TRUE(l.sceneMap.empty()) << l.sceneMap;  // a frame is never the scene map
  touch(seq / "lidar_data" / "seq008_flat_map.pcd");
  l = discoverSequence(seq);
  EXPECT_EQ(l.sceneMap.filename(), "seq008_flat_map.pcd");
  EXPECT_EQ(l.lidarFramesDir, l.root / "lidar_data");
  EXPECT_EQ(captureHints(l).size(), 3u);  // detections, motion, labels; the map is there

  // lidar_frames_rot/ wins when both exist; a folder with only a map has no frames.
  fs::create_directories(seq / "lidar_data" / "lidar_frames_rot");
  EXPECT_EQ(discoverSequence(seq).lidarFramesDir, l.root / "lidar_data" / "lidar_frames_rot");
  fs::remove(seq / "lidar_data" / "lidar_frames_rot");
  fs::remove(seq / "lidar_data" / "1634710215_123.pcd");
  fs::remove(seq / "lidar_data" / "1634710215_173.pcd");
  l = discoverSequence(seq);
  EXPECT_TRUE(l.lidarFramesDir.empty());
  EXPECT_FALSE(captureHints(l).at(0).runnable);
}

}  // namespace
}  // namespace s4d
