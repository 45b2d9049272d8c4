// Calibration on generated sequences: PnP from simulated picks (1 px noise) against the
// generator's true lidar2cam, the ground plane of the generated scene, and the headless
// `pnp` and `calibrate-intrinsics` commands end to end.
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/base/file_util.h"
#include "core/calib/pnp_solver.h"
#include "core/commands/command.h"
#include "core/labels/labels.h"
#include "core/points/ground_plane.h"
#include "core/sequence/sequence.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "cached_capture.h"
#include "test_support.h"

namespace s4d {
namespace {

namespace fs = std::filesystem;

// A light capture with a full-HD camera (the real SLOPER4D resolution), few video frames.
fs::path generate(const fs::path& dir, std::uint64_t seed) {
  synth::SynthOptions o = synth::lightSynthOptions(6);
  o.seed = seed;
  o.videoWidth = 1920;
  o.videoHeight = 1080;
  o.fps = 2;
  test::generateCaptureCached(o, dir);
  return dir;
}

Eigen::Isometry3d trueLidarToCamera(const fs::path& seq) {
  const auto j = nlohmann::json::parse(readFileText(seq / "ground_truth/calibration.json"));
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = j["RGB_info"]["lidar2cam"][r][c].get<double>();
  return Eigen::Isometry3d(m);
}

// 12 picks of scene points (LiDAR returns of frame `frame`) seen in the image, 1 px noise.
std::vector<calib::Correspondence> simulatePicks(const Sequence& seq, std::size_t frame,
                                                 const CameraIntrinsics& k,
                                                 const Eigen::Isometry3d& lidarToCamera,
                                                 std::mt19937& rng, int count = 12) {
  const Eigen::Isometry3d camPose =
      lidarToCamera * seq.lidarTrajectory()[frame].isometry().inverse();
  const auto cloud = seq.lidarFrame(frame);
  std::vector<calib::Correspondence> visible;
  for (const auto& p : cloud->xyz) {
    const Eigen::Vector3d pw = p.cast<double>();
    const Eigen::Vector3d pc = camPose * pw;
    if (pc.z() < 1.0 || pc.z() > 40) continue;
    const auto px = projectCameraPoint(k, pc);
    if (!px || px->x() < 20 || px->y() < 20 || px->x() > k.width - 20 || px->y() > k.height - 20)
      continue;
    visible.push_back({*px, pw});
  }
  EXPECT_GT(visible.size(), 200u);
  std::shuffle(visible.begin(), visible.end(), rng);
  std::normal_distribution<double> noise(0, 1.0);
  std::vector<calib::Correspondence> picks;
  // Spread the picks: each at least 60 px from the earlier ones, as an annotator would.
  for (const auto& v : visible) {
    bool farEnough = true;
    for (const auto& p : picks) farEnough &= (p.pixel - v.pixel).norm() > 60;
    if (!farEnough) continue;
    picks.push_back({v.pixel + Eigen::Vector2d(noise(rng), noise(rng)), v.world});
    if (static_cast<int>(picks.size()) == count) break;
  }
  EXPECT_EQ(static_cast<int>(picks.size()), count);
  return picks;
}

TEST(CalibOnSynth, PnpFromTwelveNoisyPicksMeetsTheAccuracy) {
  double worstRot = 0, worstTrans = 0, sumRot = 0, sumTrans = 0;
  int runs = 0;
  for (const std::uint64_t seqSeed : {1u, 2u, 3u}) {
    test::TempDir dir("calib_synth");
    const fs::path root = generate(dir / "seq", seqSeed);
    const auto seq = Sequence::open(root);
    const labels::Labels l = labels::readLabels(seq->layout().labels);
    ASSERT_TRUE(l.rgbInfo);
    const CameraIntrinsics k = l.rgbInfo->camera;
    EXPECT_EQ(k.width, 1920);
    const Eigen::Isometry3d truth = trueLidarToCamera(root);
    EXPECT_TRUE(truth.matrix().isApprox(l.rgbInfo->lidarToCamera, 1e-9));
    for (unsigned pickSeed = 0; pickSeed < 4; ++pickSeed) {
      std::mt19937 rng(100 * seqSeed + pickSeed);
      const std::size_t frame = (20 + 25 * pickSeed) % seq->lidarFrameCount();
      const auto picks = simulatePicks(*seq, frame, k, truth, rng);
      const auto r = calib::solveLidarToCamera(picks, k, seq->lidarTrajectory()[frame].isometry());
      const double dr = calib::rotationErrorDeg(r.lidarToCamera, truth);
      const double dt = calib::translationError(r.lidarToCamera, truth);
      std::printf("seq seed %llu frame %zu: rotation %.4f deg, translation %.4f m, rms %.2f px\n",
                  static_cast<unsigned long long>(seqSeed), frame, dr, dt, r.inlierRmsPx);
      EXPECT_LT(dr, 0.3) << "seed " << seqSeed << " frame " << frame;
      EXPECT_LT(dt, 0.03) << "seed " << seqSeed << " frame " << frame;
      EXPECT_EQ(r.inlierCount, 12);
      worstRot = std::max(worstRot, dr);
      worstTrans = std::max(worstTrans, dt);
      sumRot += dr;
      sumTrans += dt;
      ++runs;
    }
  }
  std::printf(
      "PnP on synth, %d runs: rotation mean %.4f worst %.4f deg; translation mean %.4f "
      "worst %.4f m\n",
      runs, sumRot / runs, worstRot, sumTrans / runs, worstTrans);
}

TEST(CalibOnSynth, GroundPlaneOfTheGeneratedSceneIsZEqualsZero) {
  test::TempDir dir("calib_ground");
  const fs::path root = generate(dir / "seq", 5);
  const auto seq = Sequence::open(root);
  const std::size_t frame = 10;
  const auto cloud = seq->lidarFrame(frame);
  points::GroundPlaneOptions o;
  o.center = seq->lidarTrajectory()[frame].translation;
  o.radius = 8;
  NullJobContext job;
  const auto g = points::fitGroundPlane(*cloud, o, job);
  std::printf("synth ground: %zu of %zu points, tilt %.4f deg, height %.4f m\n", g.inliers.size(),
              cloud->size(), g.tiltDeg, g.height);
  EXPECT_LT(g.tiltDeg, 0.3);
  EXPECT_NEAR(g.height, 0.0, 0.01);  // the generator's ground is z = 0, range noise 1 cm
  EXPECT_GT(g.inliers.size(), cloud->size() / 5);
}

int runCli(const std::string& name, const std::vector<std::string>& args, std::string& out,
           std::string& err) {
  cli::registerBuiltinCommands();
  const cli::CommandInfo* c = cli::findCommand(name);
  if (!c) return -100;
  std::ostringstream o, e;
  NullJobContext job;
  cli::CommandContext ctx{args, o, e, job};
  const int code = cli::runCommand(*c, ctx);
  out = o.str();
  err = e.str();
  return code;
}

TEST(CalibOnSynth, HeadlessPnpCommand) {
  test::TempDir dir("calib_cmd");
  const fs::path root = generate(dir / "seq", 7);
  const auto seq = Sequence::open(root);
  const labels::Labels l = labels::readLabels(seq->layout().labels);
  const Eigen::Isometry3d truth = trueLidarToCamera(root);
  std::mt19937 rng(42);
  auto picks = simulatePicks(*seq, 30, l.rgbInfo->camera, truth, rng, 14);
  picks[3].pixel += Eigen::Vector2d(40, 40);  // one wrong pick
  calib::writeCorrespondences(dir / "pairs.txt", picks);
  std::string out, err;
  ASSERT_EQ(
      runCli("pnp",
             {root.string(), "--pairs", (dir / "pairs.txt").string(), "--frame", "30", "--json"},
             out, err),
      cli::kExitOk)
      << err;
  const auto j = nlohmann::json::parse(out);
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = j["lidar2cam"][r][c].get<double>();
  EXPECT_LT(calib::rotationErrorDeg(Eigen::Isometry3d(m), truth), 0.3);
  EXPECT_LT(calib::translationError(Eigen::Isometry3d(m), truth), 0.03);
  EXPECT_EQ(j["inliers"].get<int>(), 13);
  EXPECT_TRUE(j["residuals"][3]["outlier"].get<bool>());
  EXPECT_LT(j["change_from_rgb_info"]["rotation_deg"].get<double>(), 0.3);
  // Text output names the outlier.
  ASSERT_EQ(runCli("pnp", {root.string(), "--pairs", (dir / "pairs.txt").string(), "--frame", "30"},
                   out, err),
            cli::kExitOk);
  EXPECT_NE(out.find("pair 4:"), std::string::npos) << out;
  EXPECT_NE(out.find("OUTLIER"), std::string::npos) << out;

  // Bad input: too few pairs -> bad input naming the pairs file; bad frame -> usage.
  picks.resize(5);
  calib::writeCorrespondences(dir / "five.txt", picks);
  EXPECT_EQ(runCli("pnp", {root.string(), "--pairs", (dir / "five.txt").string()}, out, err),
            cli::kExitBadInput);
  EXPECT_NE(err.find("five.txt"), std::string::npos) << err;
  EXPECT_NE(err.find("at least 6"), std::string::npos) << err;
  EXPECT_EQ(
      runCli("pnp", {root.string(), "--pairs", (dir / "pairs.txt").string(), "--frame", "100000"},
             out, err),
      cli::kExitUsage);
  EXPECT_EQ(runCli("pnp", {root.string()}, out, err), cli::kExitUsage);
  std::ofstream(dir / "garbled.txt") << "1 2 3\n";
  EXPECT_EQ(runCli("pnp", {root.string(), "--pairs", (dir / "garbled.txt").string()}, out, err),
            cli::kExitBadInput);
  EXPECT_NE(err.find("line 1"), std::string::npos) << err;
}

TEST(CalibOnSynth, HeadlessCalibrateIntrinsicsCommand) {
  test::TempDir dir("calib_cmd_int");
  for (const auto& e :
       fs::directory_iterator(test::sharedTestData() / "calib/opencv_stereo_chessboard_9x6"))
    if (e.path().filename().string().rfind("left", 0) == 0)
      fs::copy_file(e.path(), dir / e.path().filename().string());
  std::string out, err;
  ASSERT_EQ(
      runCli("calibrate-intrinsics",
             {"--images", dir.path().string(), "--board", "9x6", "--square", "0.025", "--json"},
             out, err),
      cli::kExitOk)
      << err;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["views"].size(), 13u);
  EXPECT_GT(j["intrinsics"][0].get<double>(), 480);
  EXPECT_LT(j["rms_error_px"].get<double>(), 0.8);
  ASSERT_EQ(
      runCli("calibrate-intrinsics",
             {"--images", dir.path().string(), "--board", "9x6", "--square", "0.025"}, out, err),
      cli::kExitOk);
  EXPECT_NE(out.find("left01.jpg: used"), std::string::npos) << out;
  EXPECT_EQ(
      runCli("calibrate-intrinsics",
             {"--images", dir.path().string(), "--board", "9by6", "--square", "0.025"}, out, err),
      cli::kExitUsage);
  EXPECT_EQ(
      runCli("calibrate-intrinsics", {"--images", dir.path().string(), "--board", "9x6"}, out, err),
      cli::kExitUsage);
  EXPECT_EQ(runCli("calibrate-intrinsics", {"--board", "9x6", "--square", "0.025"}, out, err),
            cli::kExitUsage);
  EXPECT_EQ(runCli("calibrate-intrinsics",
                   {"--images", (dir / "none").string(), "--board", "9x6", "--square", "0.025"},
                   out, err),
            cli::kExitBadInput);
}

}  // namespace
}  // namespace s4d
