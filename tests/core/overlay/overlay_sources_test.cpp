// Overlay inputs of a generated capture against its files and ground truth: boxes equal the
// MOT file's, the performer's track is the true one, the performer's points land in the
// true box; broken files are FormatErrors naming them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/base/error.h"
#include "core/base/job.h"
#include "core/formats/trajectory_io.h"
#include "core/overlay/overlay_sources.h"
#include "core/synth/generator.h"
#include "cached_capture.h"
#include "test_support.h"

namespace s4d::overlay {
namespace {
namespace fs = std::filesystem;

class OverlaySources : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("overlay");
    test::generateCaptureCached(synth::lightSynthOptions(6), dir_->path());
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path root() { return dir_->path(); }
  static OverlayFiles files() {
    OverlayFiles f;
    f.labels = root() / "seq001_synth_labels.pkl";
    f.datasetParams = root() / "dataset_params.json";
    f.detectionsMot = root() / "seq001_synth_tracks_mot.txt";
    f.detectionsCoco = root() / "seq001_synth_detections_coco.json";
    return f;
  }
  static Trajectory trajectory() {
    return readSloperTrajectory(root() / "lidar_data" / "lidar_trajectory.txt");
  }
  static test::TempDir* dir_;
};
test::TempDir* OverlaySources::dir_ = nullptr;

// Python prints lines "x1 y1 x2 y2 id" for one 0-based video frame of the MOT file.
std::string pythonBoxes(const fs::path& mot, int frame) {
  std::ostringstream s;
  s << "for line in open(r'" << mot.string() << "'):\n"
    << "    v = [float(x) for x in line.split(',')]\n"
    << "    if int(v[0]) - 1 == " << frame << ":\n"
    << "        print('%.4f %.4f %.4f %.4f %d' % (v[2], v[3], v[2] + v[4], v[3] + v[5], "
       "int(v[1])))\n";
  return s.str();
}

TEST_F(OverlaySources, BoxesOfAFrameAreTheMotFilesAndThePerformerIsTheTrueTrack) {
  const Trajectory traj = trajectory();
  const OverlayInputs in = loadOverlayInputs(files(), traj, traj.size());
  ASSERT_TRUE(in.camera);
  EXPECT_GT(in.camera->width, 0);
  for (int frame : {0, 30, 77}) {
    OverlayRequest r;
    r.videoFrame = frame;
    const FrameOverlay o = buildFrameOverlay(in, r);
    const auto py = test::runPython(pythonBoxes(files().detectionsMot, frame));
    ASSERT_EQ(py.exitCode, 0) << py.output;
    std::istringstream lines(py.output);
    std::size_t n = 0;
    for (double x1, y1, x2, y2; lines >> x1 >> y1 >> x2 >> y2;) {
      int id = 0;
      lines >> id;
      ASSERT_LT(n, o.boxes.size());
      EXPECT_NEAR(o.boxes[n].box.x1, x1, 1e-3);
      EXPECT_NEAR(o.boxes[n].box.y1, y1, 1e-3);
      EXPECT_NEAR(o.boxes[n].box.x2, x2, 1e-3);
      EXPECT_NEAR(o.boxes[n].box.y2, y2, 1e-3);
      EXPECT_EQ(o.boxes[n].trackId, id);
      EXPECT_EQ(o.boxes[n].performer, id == in.performerTrack);
      ++n;
    }
    EXPECT_EQ(n, o.boxes.size()) << "frame " << frame;
    EXPECT_GT(n, 0u);
  }
  // tracks.json: the track ID the truth calls "performer" most often.
  const auto py = test::runPython(
      "import json, collections\n"
      "t = json.load(open(r'" +
      (root() / "ground_truth" / "tracks.json").string() +
      "'))\n"
      "print(collections.Counter(d['track_id'] for d in t if d['truth'] == "
      "'performer').most_common(1)[0][0])\n");
  ASSERT_EQ(py.exitCode, 0) << py.output;
  EXPECT_EQ(in.performerTrack, std::stoi(py.output));
}

TEST_F(OverlaySources, SkeletonsCarryTheirTrackIds) {
  const Trajectory traj = trajectory();
  const OverlayInputs in = loadOverlayInputs(files(), traj, traj.size());
  ASSERT_FALSE(in.skeletonsByVideoFrame.empty());
  std::size_t withId = 0;
  for (const auto& frame : in.skeletonsByVideoFrame)
    for (const Detection& d : frame) withId += d.trackId >= 0;
  EXPECT_GT(withId, 0u);
  OverlayRequest r;
  r.videoFrame = 10;
  EXPECT_FALSE(buildFrameOverlay(in, r).skeletonBones.empty());
}

TEST_F(OverlaySources, PerformerPointsAndMeshLandInTheTrueBox) {
  // Video frame 3m and LiDAR frame 7 + 2m share one instant (video offset 0.35 s, 30 fps vs
  // 20 Hz; the 1e-4 drift moves it by well under a millisecond here).
  const Trajectory traj = trajectory();
  const OverlayInputs in = loadOverlayInputs(files(), traj, traj.size());
  const auto py = test::runPython(
      "import numpy as np\n"
      "b = np.load(r'" +
      (root() / "ground_truth" / "video_truth.npz").string() +
      "')['boxes']\n"
      "for j in range(0, 120, 9): print(j, *('%.3f' % v for v in b[j]))\n");
  ASSERT_EQ(py.exitCode, 0) << py.output;
  std::istringstream lines(py.output);
  int checked = 0;
  for (int j; lines >> j;) {
    std::string v[4];
    for (auto& s : v) lines >> s;
    if (v[0] == "nan") continue;
    const Box2d truth{std::stod(v[0]), std::stod(v[1]), std::stod(v[2]), std::stod(v[3])};
    OverlayRequest r;
    r.videoFrame = j;
    r.lidarFrame = 7 + 2 * j / 3;
    r.layers.performerPoints = r.layers.mesh = true;
    const FrameOverlay o = buildFrameOverlay(in, r);
    if (o.performerPoints.empty()) continue;
    std::size_t inside = 0;
    for (const auto& p : o.performerPoints)
      inside += p.pixel.x() > truth.x1 - 8 && p.pixel.x() < truth.x2 + 8 &&
                p.pixel.y() > truth.y1 - 8 && p.pixel.y() < truth.y2 + 8;
    EXPECT_GE(inside, o.performerPoints.size() * 9 / 10) << "video frame " << j;
    ASSERT_FALSE(o.meshEdges.empty()) << "video frame " << j;
    ++checked;
  }
  EXPECT_GE(checked, 5);
}

TEST_F(OverlaySources, MissingFilesAreNotesBrokenFilesAreFormatErrors) {
  OverlayFiles none;
  const OverlayInputs empty = loadOverlayInputs(none, {}, 0);
  EXPECT_FALSE(empty.camera);
  EXPECT_FALSE(empty.notes.empty());
  EXPECT_EQ(buildFrameOverlay(empty, OverlayRequest{}).boxes.size(), 0u);

  test::TempDir tmp("overlaybad");
  OverlayFiles bad;
  bad.detectionsMot = tmp / "tracks_mot.txt";
  std::ofstream(bad.detectionsMot) << "1,1,10,20,30\n";  // 5 columns
  EXPECT_THROW(
      {
        try {
          loadOverlayInputs(bad, {}, 0);
        } catch (const FormatError& e) {
          EXPECT_NE(std::string(e.what()).find("tracks_mot.txt"), std::string::npos) << e.what();
          throw;
        }
      },
      FormatError);
  OverlayFiles badLabels;
  badLabels.labels = tmp / "x_labels.pkl";
  std::ofstream(badLabels.labels) << "\x80\x04truncated";
  EXPECT_THROW(loadOverlayInputs(badLabels, {}, 0), FormatError);
}

}  // namespace
}  // namespace s4d::overlay
