// End-to-end tests of the generator on light settings: the files, their determinism and the
// consistency of the ground truth with what the sensors recorded.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/base/file_util.h"
#include "core/body/lbs.h"
#include "core/body/procedural_body.h"
#include "core/npz/npz.h"
#include "core/pointcloud/pcd.h"
#include "core/synth/generator.h"
#include "core/synth/scanner_rig.h"
#include "cached_capture.h"
#include "test_support.h"

namespace s4d::synth {
namespace {
namespace fs = std::filesystem;

class SynthCapture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("synth");
    summary_ = test::generateCaptureCached(lightSynthOptions(6.0), dir_->path() / "seq");
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path seq() { return dir_->path() / "seq"; }
  static test::TempDir* dir_;
  static SynthSummary summary_;
};
test::TempDir* SynthCapture::dir_ = nullptr;
SynthSummary SynthCapture::summary_;

TEST_F(SynthCapture, WritesTheSloper4dLayout) {
  EXPECT_EQ(summary_.lidarFrames, 120);
  const fs::path s = seq();
  EXPECT_TRUE(fs::exists(s / "lidar_data/lidar_trajectory.txt"));
  EXPECT_TRUE(fs::exists(s / "lidar_data/seq001_synth_120frames.ply"));
  EXPECT_TRUE(fs::exists(s / "lidar_data/lidar_frames_rot/1634710215_000.pcd"));
  EXPECT_TRUE(fs::exists(s / "lidar_data/lidar_frames_rot/1634710215_050.pcd"));
  EXPECT_TRUE(fs::exists(s / "rgb_data/seq001_synth.MP4"));
  EXPECT_TRUE(fs::exists(s / "mocap_data/seq001_synth_second.bvh"));
  EXPECT_TRUE(fs::exists(s / "mocap_data/seq001_synth_second.npz"));
  EXPECT_TRUE(fs::exists(s / "seq001_synth_labels.pkl"));
  EXPECT_TRUE(fs::exists(s / "dataset_params.json"));
  for (const char* f : {"README.md", "sync.json", "smpl_gt.npz", "video_truth.npz",
                        "human_points.json", "tracks.json", "calibration.json", "scene_mesh.ply"})
    EXPECT_TRUE(fs::exists(s / "ground_truth" / f)) << f;
  int pcds = 0;
  for (const auto& e : fs::directory_iterator(s / "lidar_data/lidar_frames_rot"))
    pcds += e.is_regular_file();
  EXPECT_EQ(pcds, 120);
  EXPECT_GT(summary_.humanPoints, 500u);
}

// Every file is byte-identical, the MP4 too, even when the second run renders on one thread.
// (The video differed from run to run until x264's macroblock tree was turned off for sizes
// that are not multiples of 16: it read uninitialised padding.)
TEST_F(SynthCapture, SameSeedGivesIdenticalFiles) {
  test::TempDir other("synth2");
  NullJobContext job;
  SynthOptions oneThread = lightSynthOptions(6.0);
  oneThread.threads = 1;
  generateCapture(oneThread, other.path() / "seq", job);
  int compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(seq())) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), seq());
    ASSERT_TRUE(fs::exists(other.path() / "seq" / rel)) << rel;
    EXPECT_TRUE(readFileBytes(e.path()) == readFileBytes(other.path() / "seq" / rel)) << rel;
    ++compared;
  }
  EXPECT_GT(compared, 130);
}

TEST_F(SynthCapture, HumanPointsLieOnTheTrueMesh) {
  const BodyModel model = makeProceduralBodyModel();
  NpzReader gt(seq() / "ground_truth/smpl_gt.npz");
  const auto poses = gt.read("poses").toDoubles(), trans = gt.read("trans").toDoubles(),
             betasV = gt.read("betas").toDoubles();
  std::array<double, 10> betas{};
  for (int i = 0; i < 10; ++i) betas[i] = betasV[i];
  const ShapedBody shaped = shapeBody(model, betas);
  const std::string json = readFileText(seq() / "ground_truth/human_points.json");
  // Check a few frames: every performer point is within noise of some mesh vertex.
  int checked = 0;
  for (int frame : {10, 40, 70, 100}) {
    const auto key = "\"frame_id\":" + std::to_string(frame) + ",";
    const auto at = json.find(key);
    ASSERT_NE(at, std::string::npos);
    const auto open = json.find('[', at), close = json.find(']', open);
    std::stringstream list(json.substr(open + 1, close - open - 1));
    std::vector<int> idx;
    for (std::string tok; std::getline(list, tok, ',');) idx.push_back(std::stoi(tok));
    const auto pcdAt = json.find("\"pcd\":\"", at) + 7;
    const std::string pcd = json.substr(pcdAt, json.find('"', pcdAt) - pcdAt);
    const PointCloud cloud = readPcd(seq() / "lidar_data/lidar_frames_rot" / pcd).cloud;
    SmplPose pose;
    for (int k = 0; k < 72; ++k) pose[k] = poses[frame * 72 + k];
    const Eigen::Vector3d t(trans[frame * 3], trans[frame * 3 + 1], trans[frame * 3 + 2]);
    const BodyFrame b = evaluateFrame(model, shaped, pose, t, true);
    for (const int i : idx) {
      ASSERT_LT(static_cast<std::size_t>(i), cloud.size());
      const Eigen::Vector3d p = cloud.xyz[i].cast<double>();
      double best = 1e9;
      for (Eigen::Index v = 0; v < b.vertices.rows(); ++v)
        best = std::min(best, (b.vertices.row(v).transpose() - p).norm());
      EXPECT_LT(best, 0.06) << "frame " << frame << " point " << i;  // spacing + 4 sigma noise
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
}

TEST_F(SynthCapture, ProjectedTrueJointsFallInsideTrueBoxes) {
  NpzReader vt(seq() / "ground_truth/video_truth.npz");
  const auto cams = vt.read("cam_pose").toDoubles(), joints = vt.read("joints").toDoubles(),
             boxes = vt.read("boxes").toDoubles();
  const std::string calib = readFileText(seq() / "ground_truth/calibration.json");
  ASSERT_NE(calib.find("intrinsics"), std::string::npos);
  const RigCalibration rig = makeRig(320, 180, 30, 45);
  const auto m = vt.read("boxes").dim(0);
  EXPECT_EQ(static_cast<int>(m), summary_.videoFrames);
  int inside = 0, total = 0;
  for (std::uint64_t j = 0; j < m; ++j) {
    if (std::isnan(boxes[4 * j])) continue;
    Eigen::Matrix4d c;
    for (int a = 0; a < 16; ++a) c(a / 4, a % 4) = cams[16 * j + a];
    Eigen::Isometry3d w2c(c);
    for (int q = 0; q < 24; ++q) {
      const Eigen::Vector3d p(joints[(j * 24 + q) * 3], joints[(j * 24 + q) * 3 + 1],
                              joints[(j * 24 + q) * 3 + 2]);
      const auto px = projectWorldPoint(rig.intrinsics, w2c, p);
      ASSERT_TRUE(px);
      if (px->x() < 0 || px->y() < 0 || px->x() > 319 || px->y() > 179) continue;  // clipped
      ++total;
      inside += px->x() >= boxes[4 * j] - 0.5 && px->x() <= boxes[4 * j + 2] + 0.5 &&
                px->y() >= boxes[4 * j + 1] - 0.5 && px->y() <= boxes[4 * j + 3] + 0.5;
    }
  }
  EXPECT_GT(total, 1000);
  EXPECT_EQ(inside, total);
}

TEST_F(SynthCapture, ClockModelsReproduceTheJumpTimesAcrossStreams) {
  if (!test::pythonWithNumpyAvailable()) GTEST_SKIP() << "no numpy";
  // Jumps found independently in each stream's own data, mapped to the LiDAR clock by
  // sync.json, must agree with the LiDAR-side truth (pelvis peaks at LiDAR frames).
  const auto r = test::runPython(R"(
import json, numpy as np
d = ")" + seq().string() + R"("
s = json.load(open(d + "/ground_truth/sync.json"))
gt = np.load(d + "/ground_truth/smpl_gt.npz"); imu = np.load(d + "/mocap_data/seq001_synth_second.npz")
vt = np.load(d + "/ground_truth/video_truth.npz")
def peaks(z, t):
    out = []
    for i in range(1, len(z) - 1):
        if z[i] >= z[i-1] and z[i] > z[i+1] and z[i] - np.median(z) > 0.15: out.append(t[i])
    return np.array(out)
lid = peaks(gt["trans"][:, 2], gt["lidar_tstamps"])
ti = np.arange(len(imu["trans"])) / float(imu["mocap_framerate"])
imu_l = (1 + s["imu"]["drift"]) * peaks(imu["trans"][:, 2], ti) + s["imu"]["offset"]
tv = np.arange(len(vt["joints"])) / 30.0
vid_l = (1 + s["video"]["drift"]) * peaks(vt["joints"][:, 0, 2], tv) + s["video"]["offset"]
apex = np.array(json.load(open(d + "/dataset_params.json"))["lidar_sync"])
print(len(lid), len(imu_l), len(vid_l), len(apex))
assert len(apex) == 4 and len(lid) == 4 and len(imu_l) == 4, (lid, imu_l)
assert np.abs(lid - apex).max() <= 0.051, (lid, apex)
assert np.abs(imu_l - apex).max() <= 0.011, (imu_l, apex)
# the video starts after the first jumps: every video peak must match some apex
assert len(vid_l) >= 2 and all(np.abs(apex - v).min() <= 0.034 for v in vid_l), (vid_l, apex)
print("ok")
)");
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("ok"), std::string::npos) << r.output;
}

TEST_F(SynthCapture, LabelPickleLoadsWithTheDocumentedShapes) {
  if (!test::pythonWithNumpyAvailable()) GTEST_SKIP() << "no numpy";
  const auto r = test::runPython(R"(
import pickle, numpy as np
d = pickle.load(open(")" + (seq() / "seq001_synth_labels.pkl").string() +
                                 R"(", "rb"))
n = d["total_frames"]
assert n == 120 and d["frame_num"] == list(range(120)) and abs(d["framerate"] - 20) < 1e-9
fp, sp = d["first_person"], d["second_person"]
assert fp["lidar_traj"].shape == (n, 9) and fp["pose"].shape == (n, 72) and fp["mocap_trans"].shape == (n, 3)
assert sp["pose"].shape == (n, 72) and sp["mocap_trans"].shape == (n, 3) and sp["beta"].shape == (10,)
assert "opt_pose" not in sp and sp["gender"] == "male"
assert len(sp["point_clouds"]) == len(sp["point_frame"]) > 0
assert all(p.ndim == 2 and p.shape[1] == 3 for p in sp["point_clouds"])
assert set(sp["point_frame"]) <= set(d["frame_num"])
info = d["RGB_info"]
assert info["width"] == 320 and info["height"] == 180 and len(info["intrinsics"]) == 4
assert len(info["dist"]) == 5 and np.asarray(info["lidar2cam"]).shape == (4, 4)
f = d["RGB_frames"]
assert all(len(f[k]) == n for k in ["file_basename", "lidar_tstamps", "bbox", "skel_2d", "cam_pose"])
assert any(len(b) == 4 for b in f["bbox"]) and any(b == [] for b in f["bbox"])
assert all(np.asarray(s).shape in [(17, 3), (0,)] for s in f["skel_2d"])
# cam_pose = lidar2cam * world2lidar, world2lidar from lidar_traj (scalar-last quaternion)
i = 60; x, y, z, qx, qy, qz, qw = fp["lidar_traj"][i, 1:8]
R = np.array([[1-2*(qy*qy+qz*qz), 2*(qx*qy-qz*qw), 2*(qx*qz+qy*qw)],
              [2*(qx*qy+qz*qw), 1-2*(qx*qx+qz*qz), 2*(qy*qz-qx*qw)],
              [2*(qx*qz-qy*qw), 2*(qy*qz+qx*qw), 1-2*(qx*qx+qy*qy)]])
w2l = np.eye(4); w2l[:3, :3] = R.T; w2l[:3, 3] = -R.T @ [x, y, z]
assert np.abs(np.asarray(info["lidar2cam"]) @ w2l - f["cam_pose"][i]).max() < 1e-5
print("ok")
)");
  EXPECT_EQ(r.exitCode, 0) << r.output;
}

TEST_F(SynthCapture, VideoHasTheExpectedFrameCountAndSize) {
  const auto r = test::runCommand(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames,width,height -of csv=p=0 " +
      (seq() / "rgb_data/seq001_synth.MP4").string());
  ASSERT_EQ(r.exitCode, 0) << r.output;
  // (6 s - 0.35 s offset) / (1 + drift) * 30 fps, rounded down, plus frame 0.
  EXPECT_EQ(summary_.videoFrames, 170);
  EXPECT_EQ(r.output, "320,180," + std::to_string(summary_.videoFrames) + "\n");
}

}  // namespace
}  // namespace s4d::synth
