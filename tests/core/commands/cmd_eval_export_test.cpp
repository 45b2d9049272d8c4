// The `eval`, `export`, `ape` and `rpe` headless commands through their registry entries:
// hand-computable TUM / KITTI cases, numpy on the real KITTI files, a generated sequence for
// eval and export, and the exit codes batch runs rely on.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/commands/command.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "cached_capture.h"
#include "test_support.h"
#include "tests/core/commands/command_runner.h"

namespace s4d::cli {
namespace {

int run(const std::string& name, const std::vector<std::string>& args, std::string& out) {
  std::string err;
  const int code = runNamedCommand(name, args, out, err);
  out += err;
  return code;
}

nlohmann::json runJson(const std::string& name, std::vector<std::string> args) {
  args.push_back("--json");
  std::string out;
  const int code = run(name, args, out);
  EXPECT_EQ(code, kExitOk) << out;
  return code == kExitOk ? nlohmann::json::parse(out) : nlohmann::json::object();
}

void writeText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

// Reference on the x axis, estimate drifting in y by 0.1 per pose: APE errors 0, .1, .2, .3;
// every relative motion is off by (0, 0.1, 0).
struct LineCase {
  test::TempDir dir{"cmdape"};
  LineCase() {
    std::string ref = "# t x y z qx qy qz qw\n", est = ref, kref, kest;
    for (int i = 0; i < 4; ++i) {
      ref += std::to_string(i) + ".0 " + std::to_string(i) + " 0 0 0 0 0 1\n";
      est += std::to_string(i) + ".0 " + std::to_string(i) + " " + std::to_string(0.1 * i) +
             " 0 0 0 0 1\n";
      kref += "1 0 0 " + std::to_string(i) + " 0 1 0 0 0 0 1 0\n";
      kest += "1 0 0 " + std::to_string(i) + " 0 1 0 " + std::to_string(0.1 * i) + " 0 0 1 0\n";
    }
    writeText(dir / "ref.tum", ref);
    writeText(dir / "est.tum", est);
    writeText(dir / "ref.kitti", kref);
    writeText(dir / "est.kitti", kest);
  }
};

TEST(CmdApe, HandComputedStatisticsOnTumAndKitti) {
  LineCase c;
  for (const std::string ext : {"tum", "kitti"}) {
    const auto j = runJson("ape", {(c.dir / ("ref." + ext)).string(),
                                   (c.dir / ("est." + ext)).string(), "--format", ext});
    EXPECT_NEAR(j["rmse"].get<double>(), std::sqrt(0.035), 1e-9) << ext;
    EXPECT_NEAR(j["mean"].get<double>(), 0.15, 1e-9) << ext;
    EXPECT_NEAR(j["median"].get<double>(), 0.15, 1e-9) << ext;
    EXPECT_NEAR(j["std"].get<double>(), std::sqrt(0.0125), 1e-9) << ext;
    EXPECT_NEAR(j["min"].get<double>(), 0.0, 1e-9) << ext;
    EXPECT_NEAR(j["max"].get<double>(), 0.3, 1e-9) << ext;
    EXPECT_NEAR(j["sse"].get<double>(), 0.14, 1e-9) << ext;
    EXPECT_EQ(j["matched_poses"], 4);
    const auto r = runJson("rpe", {(c.dir / ("ref." + ext)).string(),
                                   (c.dir / ("est." + ext)).string(), "--format", ext});
    EXPECT_NEAR(r["rmse"].get<double>(), 0.1, 1e-9) << ext;
    EXPECT_NEAR(r["std"].get<double>(), 0.0, 1e-9) << ext;
    EXPECT_NEAR(r["sse"].get<double>(), 0.03, 1e-9) << ext;
    // delta 2: pairs (0,2), (2,...) consecutive ids 0, 2 -> one pair off by 0.2.
    const auto r2 =
        runJson("rpe", {(c.dir / ("ref." + ext)).string(), (c.dir / ("est." + ext)).string(),
                        "--format", ext, "--delta", "2"});
    EXPECT_NEAR(r2["max"].get<double>(), 0.2, 1e-9) << ext;
  }
}

TEST(CmdApe, Se3AlignmentRemovesARigidMotionOfTheEstimate) {
  test::TempDir dir("cmdalign");
  // A square path; the estimate is it turned 90 degrees about z and moved by (5, -2, 1).
  const double pts[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0.5}, {0, 0, 1}};
  std::string ref, est;
  const double s = std::sqrt(0.5);
  for (int i = 0; i < 5; ++i) {
    const double x = pts[i][0], y = pts[i][1], z = pts[i][2];
    ref += std::to_string(i) + " " + std::to_string(x) + " " + std::to_string(y) + " " +
           std::to_string(z) + " 0 0 0 1\n";
    est += std::to_string(i) + " " + std::to_string(-y + 5) + " " + std::to_string(x - 2) + " " +
           std::to_string(z + 1) + " 0 0 " + std::to_string(s) + " " + std::to_string(s) + "\n";
  }
  writeText(dir / "r.tum", ref);
  writeText(dir / "e.tum", est);
  const auto none = runJson("ape", {(dir / "r.tum").string(), (dir / "e.tum").string()});
  EXPECT_GT(none["rmse"].get<double>(), 1.0);
  const auto se3 = runJson("ape", {(dir / "r.tum").string(), (dir / "e.tum").string(), "--align",
                                   "se3", "--pose-relation", "full"});
  EXPECT_NEAR(se3["rmse"].get<double>(), 0.0, 1e-5);
}

TEST(CmdApe, KittiFilesAgreeWithNumpy) {
  if (!test::pythonWithNumpyAvailable()) GTEST_SKIP() << "no numpy";
  const auto dir = test::sharedTestData() / "trajectories" / "kitti_00";
  const auto gt = (dir / "KITTI_00_gt.txt").string(), orb = (dir / "KITTI_00_ORB.txt").string();
  const auto res = test::runPython(R"(
import numpy as np
def load(p):
    a = np.loadtxt(p).reshape(-1, 3, 4)
    T = np.tile(np.eye(4), (a.shape[0], 1, 1)); T[:, :3, :] = a
    return T
R, E = load(")" + gt + R"("), load(")" +
                                   orb + R"(")
ape = np.linalg.norm(E[:, :3, 3] - R[:, :3, 3], axis=1)
rel = [np.linalg.inv(np.linalg.inv(R[i]) @ R[i + 1]) @ (np.linalg.inv(E[i]) @ E[i + 1])
       for i in range(len(R) - 1)]
rpe = np.array([np.linalg.norm(x[:3, 3]) for x in rel])
for v in (ape, rpe):
    print("%.12f %.12f %.12f %.12f %.12f" % (np.sqrt(np.mean(v**2)), v.mean(), np.median(v), v.std(), v.max()))
)");
  ASSERT_EQ(res.exitCode, 0) << res.output;
  std::istringstream in(res.output);
  for (const std::string metric : {"ape", "rpe"}) {
    double rmse, mean, median, std, max;
    in >> rmse >> mean >> median >> std >> max;
    const auto j = runJson(metric, {gt, orb, "--format", "kitti"});
    EXPECT_NEAR(j["rmse"].get<double>(), rmse, 1e-6 * (1 + rmse)) << metric;
    EXPECT_NEAR(j["mean"].get<double>(), mean, 1e-6 * (1 + mean)) << metric;
    EXPECT_NEAR(j["median"].get<double>(), median, 1e-6 * (1 + median)) << metric;
    EXPECT_NEAR(j["std"].get<double>(), std, 1e-6 * (1 + std)) << metric;
    EXPECT_NEAR(j["max"].get<double>(), max, 1e-6 * (1 + max)) << metric;
  }
}

const std::filesystem::path& sequence() {
  static std::unique_ptr<test::TempDir> dir;
  static std::filesystem::path seq;
  if (!dir) {
    dir = std::make_unique<test::TempDir>("cmdevalseq");
    seq = dir->path() / "seq001_synth";
    test::generateCaptureCached(synth::lightSynthOptions(6), seq);
  }
  return seq;
}

TEST(CmdEval, GroundTruthReferenceGivesTheDocumentedKeys) {
  const auto j = runJson("eval", {sequence().string(), "--reference", "ground_truth"});
  for (const char* k : {"mpjpe", "pa_mpjpe", "g_mpjpe"}) {
    ASSERT_TRUE(j.contains(k)) << k;
    EXPECT_GT(j[k].get<double>(), 0.0) << k;
  }
  for (const char* k : {"ate", "rpe"})
    for (const char* s : {"rmse", "mean", "median", "std", "min", "max", "sse"})
      EXPECT_TRUE(j[k].contains(s)) << k << "." << s;
  EXPECT_EQ(j["frames"]["paired"], j["frames"]["estimate"]);
  EXPECT_EQ(j["alignment"], "none");
  // The 6 s performer only jumps in place: the pelvis path is a line, no similarity is
  // defined, and eval says so as bad input naming the estimate.
  std::string bad;
  EXPECT_EQ(
      run("eval", {sequence().string(), "--reference", "ground_truth", "--align", "sim3"}, bad),
      kExitBadInput);
  EXPECT_NE(bad.find("current motion of seq001_synth"), std::string::npos) << bad;
  std::string text;
  EXPECT_EQ(run("eval", {sequence().string(), "--reference", "ground_truth"}, text), kExitOk);
  EXPECT_NE(text.find("G-MPJPE"), std::string::npos) << text;
}

TEST(CmdEval, GlamrEstimateIsTheGhpeBenchmark) {
  // 203 LiDAR frames as the GLAMR result has, and a performer who walks (the 6 s sequence
  // only jumps in place: its pelvis path is a line and Sim(3) is undefined).
  test::TempDir dir("cmdglamr");
  test::generateCaptureCached(synth::lightSynthOptions(10.15), dir / "seq002_walk");
  const auto glamr = test::sharedTestData() / "smpl" / "glamr_running_seed1.pkl";
  const auto j =
      runJson("eval", {(dir / "seq002_walk").string(), "--estimate", "glamr:" + glamr.string()});
  EXPECT_EQ(j["alignment"], "sim3");
  EXPECT_EQ(j["frames"]["estimate"], 203);
  EXPECT_EQ(j["frames"]["paired"], std::min(203, j["frames"]["reference"].get<int>()));
  std::string out;
  EXPECT_EQ(run("eval", {sequence().string(), "--estimate", "glamr:" + glamr.string()}, out),
            kExitBadInput)
      << out;
  EXPECT_GT(j["scale"].get<double>(), 0.0);
  for (const char* s : {"rmse", "mean", "std", "max"}) EXPECT_TRUE(j["ate"].contains(s));
}

TEST(CmdEval, ExitCodesTellBadInputFromBadUsage) {
  std::string out;
  EXPECT_EQ(run("eval", {sequence().string()}, out), kExitUsage) << out;
  EXPECT_EQ(run("eval", {sequence().string(), "--reference", "ground_truth", "--align", "x"}, out),
            kExitUsage);
  EXPECT_EQ(run("eval", {"/nonexistent/seq", "--reference", "ground_truth"}, out), kExitBadInput);
  EXPECT_EQ(run("eval", {sequence().string(), "--estimate", "glamr:/nonexistent.pkl"}, out),
            kExitBadInput);
  EXPECT_EQ(run("eval", {sequence().string(), "--reference", "/nonexistent.npz"}, out),
            kExitBadInput);
}

TEST(CmdExport, WritesDeterministicNamesAndRefusesToOverwrite) {
  test::TempDir dir("cmdexport");
  const auto out = (dir / "out").string();
  const auto j =
      runJson("export", {sequence().string(), "--out", out, "--what", "labels,tracks,report"});
  const std::vector<std::string> expected{"seq001_synth_labels.pkl", "seq001_synth_tracks.txt",
                                          "seq001_synth_report.json", "seq001_synth_report.html"};
  EXPECT_EQ(j["files"].get<std::vector<std::string>>(), expected);
  std::string text;
  EXPECT_EQ(run("export", {sequence().string(), "--out", out, "--what", "tracks"}, text),
            kExitBadInput);
  EXPECT_NE(text.find("--force"), std::string::npos) << text;
  EXPECT_EQ(run("export", {sequence().string(), "--out", out, "--what", "tracks", "--force"}, text),
            kExitOk)
      << text;
  EXPECT_EQ(run("export", {sequence().string(), "--out", out, "--what", "nope"}, text), kExitUsage);
  EXPECT_EQ(run("export", {sequence().string()}, text), kExitUsage);
}

}  // namespace
}  // namespace s4d::cli
