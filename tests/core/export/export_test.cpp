// exportSequence and its parts on a generated sequence: labels that Python's pickle + numpy
// load as the public SLOPER4D loader expects, MOT and TUM files that parse back, the overlay
// video, the report, and the refusal to overwrite.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/body/lbs.h"
#include "core/export/export_sequence.h"
#include "core/export/labels_export.h"
#include "core/export/motion_eval.h"
#include "core/export/motion_sources.h"
#include "core/export/report_export.h"
#include "core/export/tracks_export.h"
#include "core/formats/mot_text.h"
#include "core/formats/trajectory_io.h"
#include "core/labels/labels.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/video/video_reader.h"
#include "generated_sequence.h"
#include "test_support.h"

namespace s4d {
namespace {

namespace ak = annotation_kinds;

ExportResult run(const std::filesystem::path& out, const std::string& what, ExportOptions o = {}) {
  NullJobContext job;
  return exportSequence(test::generatedSequence(), out, ExportParts::parse(what), o, job);
}

bool hasTempFiles(const std::filesystem::path& dir) {
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos) return true;
  return false;
}

TEST(ExportLabels, LoadsInPythonAsThePublicLoaderExpects) {
  if (!test::pythonWithNumpyAvailable()) GTEST_SKIP() << "no numpy";
  test::TempDir dir("exlabels");
  const auto r = run(dir / "out", "labels");
  ASSERT_EQ(r.files.size(), 1u);
  const auto pkl = dir / "out" / "seq001_synth_labels.pkl";
  ASSERT_TRUE(std::filesystem::is_regular_file(pkl));
  EXPECT_FALSE(hasTempFiles(dir / "out"));
  const std::string script = R"(
import pickle, numpy as np
d = pickle.load(open(")" + pkl.string() +
                             R"(", "rb"))
sp = d["second_person"]; fp = d["first_person"]
N = len(d["frame_num"]); T = d["total_frames"]
assert N > 100, N
for k in ["opt_pose", "pose"]: assert np.asarray(sp[k]).shape == (N, 72), (k, np.asarray(sp[k]).shape)
for k in ["opt_trans", "mocap_trans", "trans"]: assert np.asarray(sp[k]).shape == (N, 3), k
assert np.array_equal(np.asarray(sp["opt_pose"]), np.asarray(sp["pose"]))  # no project: IMU
assert np.asarray(sp["beta"]).shape == (10,)
assert len(sp["point_clouds"]) == len(sp["point_frame"])
assert all(np.asarray(p).ndim == 2 and np.asarray(p).shape[1] == 3 for p in sp["point_clouds"])
assert set(sp["point_frame"]) <= set(d["frame_num"])
rf = d["RGB_frames"]
for k in ["file_basename", "lidar_tstamps", "bbox", "skel_2d", "cam_pose"]:
    assert len(rf[k]) == T, (k, len(rf[k]), T)
missing = [j for j, b in enumerate(rf["bbox"]) if isinstance(b, list) and len(b) == 0]
boxes = [j for j, b in enumerate(rf["bbox"]) if len(b) == 4]
assert len(missing) > 0 and len(boxes) > 0 and len(missing) + len(boxes) == T
assert all(np.asarray(rf["skel_2d"][j]).shape == (17, 3) for j in boxes)
info = d["RGB_info"]
L2C = np.asarray(info["lidar2cam"], dtype=float).reshape(4, 4)
traj = np.asarray(fp["lidar_traj"], dtype=float)
assert traj.shape == (N, 9)
def quat(qx, qy, qz, qw):
    return np.array([[1-2*(qy*qy+qz*qz), 2*(qx*qy-qz*qw), 2*(qx*qz+qy*qw)],
                     [2*(qx*qy+qz*qw), 1-2*(qx*qx+qz*qz), 2*(qy*qz-qx*qw)],
                     [2*(qx*qz-qy*qw), 2*(qy*qz+qx*qw), 1-2*(qx*qx+qy*qy)]])
worst = 0
for j in range(T):
    i = int(np.argmin(np.abs(traj[:, 8] - rf["lidar_tstamps"][j])))
    q = traj[i, 4:8] / np.linalg.norm(traj[i, 4:8])
    R = quat(*q).T
    W2L = np.eye(4); W2L[:3, :3] = R; W2L[:3, 3] = -R @ traj[i, 1:4]
    worst = max(worst, np.abs(np.asarray(rf["cam_pose"][j]) - L2C @ W2L).max())
assert worst < 1e-9, worst
print("OK", N, T, len(missing))
)";
  const auto res = test::runPython(script);
  EXPECT_EQ(res.exitCode, 0) << res.output;
  EXPECT_NE(res.output.find("OK"), std::string::npos) << res.output;
}

TEST(ExportLabels, ExportedLabelsServeAsAReferenceOfTheirOwnMotion) {
  test::TempDir dir("exround");
  run(dir / "out", "labels");
  const auto in = loadExportInputs(test::generatedSequence());
  const FramedMotion ref = readReferenceMotion(in.sequence->layout(),
                                               (dir / "out" / "seq001_synth_labels.pkl").string());
  ASSERT_EQ(ref.motion.size(), in.motion.motion.size());
  const FramedMotion est{in.motion.motion, in.labels.frameNum, "current"};
  const auto r = evaluateMotion(test::proceduralModel(), est, ref, {});
  EXPECT_NEAR(r.globalMpjpe.max, 0.0, 1e-9);
  EXPECT_NEAR(r.ate.statistics.max, 0.0, 1e-12);
  EXPECT_NEAR(r.rpe.statistics.max, 0.0, 1e-12);
}

// A copy of the sequence with a segmentation file, a project holding an accepted fit, track
// boxes, the performer mark and human-point edits.
struct EditedSequence {
  test::TempDir dir{"exedit"};
  std::filesystem::path seq;
  nlohmann::json segmentation;
  FramedMotion truth;
  EditedSequence() {
    seq = test::copySequence(dir.path());
    segmentation = nlohmann::json::parse(readFileText(seq / "ground_truth" / "human_points.json"));
    writeFileAtomic(seq / "seq001_synth_human_points.json", segmentation.dump());
    truth = readReferenceMotion(discoverSequence(seq), "ground_truth");
    ProjectStore store(seq / "seq001_synth.s4dproj");
    nlohmann::json poses = nlohmann::json::array(), trans = nlohmann::json::array();
    for (int i = 10; i <= 19; ++i) {
      poses.push_back(
          std::vector<double>(truth.motion.poses[i].begin(), truth.motion.poses[i].end()));
      trans.push_back(
          {truth.motion.trans[i].x(), truth.motion.trans[i].y(), truth.motion.trans[i].z()});
    }
    store.put(ak::kFitResult, "s", R"({"state":"accepted"})");
    store.put(
        ak::kFitMotion, "s",
        nlohmann::json{{"first", 10}, {"last", 19}, {"poses", poses}, {"trans", trans}}.dump());
    for (int f = 0; f < 10; ++f) {
      nlohmann::json box{{"box", {10 + f, 20, 60 + f, 150}}, {"conf", 0.9}};
      if (f < 5) {  // the detector's skeleton on the first five frames
        nlohmann::json kp = nlohmann::json::array();
        for (int k = 0; k < 17; ++k) kp.push_back({10 + f + k, 20 + 7 * k, 0.5 + 0.01 * k});
        box["keypoints"] = kp;
      }
      store.putFrameItem(ak::kTrackBox, 7, f, box.dump());
      store.putFrameItem(ak::kTrackBox, 3, f, R"({"box":[200,30,240,120],"conf":0.5})");
    }
    store.put(ak::kPerformerTrack, "performer", R"({"track":7})");
    // Calibration in the project overrides the labels' RGB_info.
    store.put(ak::kIntrinsics, "camera",
              R"({"fx":300,"fy":301,"cx":160,"cy":90,"width":320,"height":180,)"
              R"("dist":[0.01,0,0,0,0]})");
    const Eigen::Matrix4d l2c =
        labels::readLabels(seq / "seq001_synth_labels.pkl").rgbInfo->lidarToCamera;
    nlohmann::json m = nlohmann::json::array();
    for (int i = 0; i < 16; ++i) m.push_back(l2c(i / 4, i % 4) + (i == 3 ? 0.1 : 0.0));
    store.put(ak::kExtrinsics, "lidar2cam", nlohmann::json{{"matrix", m}}.dump());
    const auto& idx5 = segmentation[5]["indices"];
    store.putFrameItem(ak::kHumanPointEdit, 0, 5,
                       nlohmann::json{{"removed", {idx5[0]}}, {"added", {{1.0, 2.0, 3.0}}}}.dump());
    store.putFrameItem(ak::kHumanPointEdit, 0, 6, R"({"invalid":true})");
  }
};

TEST(ExportLabels, ProjectEditsSegmentationAndPerformerTrackAreExported) {
  EditedSequence e;
  const ExportInputs in = loadExportInputs(e.seq);
  NullJobContext job;
  const labels::Labels out = buildExportLabels(in, job);
  const auto& sp = out.secondPerson;
  ASSERT_TRUE(sp.optPose);
  for (int i = 0; i < 30; ++i) {
    const bool fitted = i >= 10 && i <= 19;
    EXPECT_EQ((*sp.optPose)[i],
              fitted ? e.truth.motion.poses[i] : in.labels.secondPerson.motion.poses[i]);
  }
  // Frame 6 was marked unusable: left out of point_frame.
  EXPECT_EQ(sp.pointFrame.size(), e.segmentation.size() - 1);
  EXPECT_EQ(std::count(sp.pointFrame.begin(), sp.pointFrame.end(), 6), 0);
  const auto cloud0 = in.sequence->lidarFrame(0);
  const auto& idx0 = e.segmentation[0]["indices"];
  ASSERT_EQ(sp.pointFrame[0], 0);
  ASSERT_EQ(sp.pointClouds[0].size(), idx0.size());
  for (std::size_t k = 0; k < idx0.size(); ++k)
    EXPECT_EQ(sp.pointClouds[0][k], cloud0->xyz[idx0[k].get<std::size_t>()]);
  const auto it5 = std::find(sp.pointFrame.begin(), sp.pointFrame.end(), 5);
  ASSERT_NE(it5, sp.pointFrame.end());
  const auto& pts5 = sp.pointClouds[std::size_t(it5 - sp.pointFrame.begin())];
  ASSERT_EQ(pts5.size(), e.segmentation[5]["indices"].size());  // one removed, one added
  EXPECT_EQ(pts5.back(), Eigen::Vector3f(1, 2, 3));
  // bbox from the performer's track 7 only.
  ASSERT_TRUE(out.rgbFrames);
  for (int f = 0; f < 12; ++f) {
    const auto& b = out.rgbFrames->bbox[f];
    if (f < 10) {
      ASSERT_TRUE(b) << f;
      EXPECT_DOUBLE_EQ(b->x1, 10 + f);
      EXPECT_DOUBLE_EQ(b->y2, 150);
    } else {
      EXPECT_FALSE(b) << f;
    }
  }
  // skel_2d from the performer's keypoints where the track has them, empty elsewhere.
  for (int f = 0; f < 12; ++f) {
    const auto& sk = out.rgbFrames->skel2d[f];
    if (f < 5) {
      ASSERT_TRUE(sk) << f;
      EXPECT_DOUBLE_EQ((*sk)[3].x, 10 + f + 3);
      EXPECT_DOUBLE_EQ((*sk)[3].y, 20 + 21);
      EXPECT_DOUBLE_EQ((*sk)[16].confidence, 0.66);
    } else {
      EXPECT_FALSE(sk) << f;
    }
  }
  // Calibration of the project: RGB_info and every cam_pose use it.
  ASSERT_TRUE(out.rgbInfo);
  EXPECT_DOUBLE_EQ(out.rgbInfo->camera.fx, 300);
  EXPECT_DOUBLE_EQ(out.rgbInfo->camera.dist[0], 0.01);
  EXPECT_NEAR(out.rgbInfo->lidarToCamera(0, 3), in.labels.rgbInfo->lidarToCamera(0, 3) + 0.1,
              1e-12);
  const auto& traj = in.labels.firstPerson.lidarTraj;
  for (std::size_t j = 0; j < out.rgbFrames->camPose.size(); j += 23) {
    const double t = out.rgbFrames->lidarTstamps[j];
    std::size_t best = 0;
    for (std::size_t i = 1; i < traj.size(); ++i)
      if (std::abs(traj[i][8] - t) < std::abs(traj[best][8] - t)) best = i;
    const Eigen::Matrix3d r =
        Eigen::Quaterniond(traj[best][7], traj[best][4], traj[best][5], traj[best][6])
            .normalized()
            .toRotationMatrix()
            .transpose();
    Eigen::Matrix4d w2l = Eigen::Matrix4d::Identity();
    w2l.topLeftCorner<3, 3>() = r;
    w2l.topRightCorner<3, 1>() = -r * Eigen::Vector3d(traj[best][1], traj[best][2], traj[best][3]);
    EXPECT_LT((*out.rgbFrames->camPose[j] - out.rgbInfo->lidarToCamera * w2l).cwiseAbs().maxCoeff(),
              1e-12)
        << j;
  }
  // Tracks come from the project: both tracks, parsed back from MOT text.
  test::TempDir out2("exedit-out");
  ASSERT_TRUE(exportTracks(in, out2 / "t.txt"));
  const auto mot = readMot(out2 / "t.txt");
  ASSERT_EQ(mot.size(), 20u);
  EXPECT_EQ(mot[0].frame, 0);
  EXPECT_EQ(mot[0].trackId, 3);
  EXPECT_EQ(mot[1].trackId, 7);
  EXPECT_DOUBLE_EQ(mot[1].box.x2, 60);
  EXPECT_DOUBLE_EQ(mot[1].score, 0.9);
}

TEST(ExportLabels, BadStoredKeypointsAreAFormatErrorNamingTheProject) {
  test::TempDir dir("exkp");
  const auto seq = test::copySequence(dir.path());
  const auto project = seq / "seq001_synth.s4dproj";
  {
    ProjectStore store(project);
    store.putFrameItem(ak::kTrackBox, 2, 0, R"({"box":[1,2,30,40],"keypoints":[[1,2,0.5]]})");
  }
  try {
    loadExportInputs(seq);
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.file(), project.string());
    EXPECT_NE(std::string(e.what()).find("keypoints"), std::string::npos) << e.what();
  }
}

TEST(ExportLabels, BadSegmentationIsAFormatErrorNamingTheFile) {
  test::TempDir dir("exbadseg");
  const auto seq = test::copySequence(dir.path());
  const auto file = seq / "seq001_synth_human_points.json";
  NullJobContext job;
  for (const std::string bad : {R"([{"frame_id":0,"indices":[999999999]}])", R"({"frame_id":0})",
                                R"([{"frame_id":0,"indices":["a"]}])", R"([{"frame_id":0,"ind)"}) {
    writeFileAtomic(file, bad);
    const ExportInputs in = loadExportInputs(seq);
    try {
      buildExportLabels(in, job);
      FAIL() << bad;
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find("human_points.json"), std::string::npos) << e.what();
    }
  }
}

TEST(ExportSequence, TracksAndTrajectoriesParseBack) {
  test::TempDir dir("extraj");
  const auto r = run(dir / "out", "tracks,trajectories");
  const auto out = dir / "out";
  const auto in = loadExportInputs(test::generatedSequence());
  const auto mot = readMot(out / "seq001_synth_tracks.txt");
  const auto src = readMot(test::generatedSequence() / "seq001_synth_tracks_mot.txt");
  ASSERT_EQ(mot.size(), src.size());
  ASSERT_FALSE(mot.empty());
  const Trajectory sensor = readTumTrajectory(out / "seq001_synth_sensor.tum");
  const Trajectory& truth = in.sequence->lidarTrajectory();
  ASSERT_EQ(sensor.size(), truth.size());
  for (std::size_t i = 0; i < sensor.size(); i += 13) {
    EXPECT_NEAR(sensor[i].time, truth[i].time, 1e-6);
    EXPECT_NEAR((sensor[i].translation - truth[i].translation).norm(), 0, 1e-8);
    EXPECT_NEAR(sensor[i].rotation.angularDistance(truth[i].rotation), 0, 1e-8);
  }
  const Trajectory body = readTumTrajectory(out / "seq001_synth_performer.tum");
  ASSERT_EQ(body.size(), in.labels.frameNum.size());
  LbsOptions o;
  o.withVertices = false;
  const auto joints = evaluateMotion(test::proceduralModel(), in.motion.motion, o).joints;
  for (std::size_t i = 0; i < body.size(); i += 11) {
    EXPECT_NEAR(body[i].time, in.labels.firstPerson.lidarTraj[i][8], 1e-6);
    EXPECT_NEAR((body[i].translation - joints[i].row(0).transpose()).norm(), 0, 1e-8);
  }
  EXPECT_TRUE(std::filesystem::is_regular_file(out / "seq001_synth_scanner_body.tum"));
  EXPECT_EQ(r.files.size(), 4u);
}

TEST(ExportSequence, OverlayVideoHasTheFramesAndDiffersFromTheSource) {
  test::TempDir dir("exvideo");
  ExportOptions o;
  o.video.maxFrames = 12;
  const auto r = run(dir / "out", "video", o);
  ASSERT_EQ(r.files.size(), 1u);
  VideoReader out(r.files[0]);
  EXPECT_EQ(out.frameCount(), 12);
  VideoReader src(test::generatedSequence() / "rgb_data" / "seq001_synth.MP4");
  EXPECT_EQ(out.info().width, src.info().width & ~1);
  EXPECT_EQ(out.info().height, src.info().height & ~1);
  EXPECT_NEAR(out.info().fps, src.info().fps, 0.01);
  // Overlays changed pixels (points, mesh, boxes), the picture is still the source's.
  const ImageRgb8 a = src.frame(6), b = out.frame(6);
  std::size_t changed = 0;
  double sum = 0;
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < 3 * b.width; ++x) {
      const int d = std::abs(int(a.row(y)[x]) - int(b.row(y)[x]));
      sum += d;
      changed += d > 60;
    }
  EXPECT_GT(changed, 200u);
  EXPECT_LT(sum / (3.0 * b.width * b.height), 40.0);
}

TEST(ExportSequence, ReportHoldsTheEvaluationAndPlots) {
  test::TempDir dir("exreport");
  const auto r = run(dir / "out", "report");
  ASSERT_EQ(r.files.size(), 2u);
  const auto j = nlohmann::json::parse(readFileText(r.files[0]));
  ASSERT_TRUE(j.contains("evaluation"));
  const auto in = loadExportInputs(test::generatedSequence());
  const FramedMotion est{in.motion.motion, in.labels.frameNum, "x"};
  const auto ev = evaluateMotion(test::proceduralModel(), est,
                                 readReferenceMotion(in.sequence->layout(), "ground_truth"), {});
  EXPECT_NEAR(j["evaluation"]["mpjpe"].get<double>(), ev.mpjpe.mean, 1e-9);
  EXPECT_NEAR(j["evaluation"]["ate"]["rmse"].get<double>(), ev.ate.statistics.rmse, 1e-12);
  EXPECT_EQ(j["evaluation"]["per_frame"]["g_mpjpe"].size(), in.labels.frameNum.size());
  EXPECT_EQ(j["sequence"], "seq001_synth");
  const std::string html = readFileText(r.files[1]);
  EXPECT_NE(html.find("<!DOCTYPE html>"), std::string::npos);
  std::size_t plots = 0;
  for (auto p = html.find("<polyline"); p != std::string::npos; p = html.find("<polyline", p + 1))
    ++plots;
  EXPECT_EQ(plots, 3u);
  EXPECT_EQ(html.find("<script"), std::string::npos);  // self-contained, no scripts
  EXPECT_NE(svgLinePlot({}, "t", "mm").find("no data"), std::string::npos);
}

TEST(ExportSequence, RefusesANonEmptyFolderUnlessForced) {
  test::TempDir dir("exforce");
  const auto out = dir / "out";
  std::filesystem::create_directories(out);
  writeFileAtomic(out / "keep.txt", "mine");
  try {
    run(out, "tracks");
    FAIL() << "no refusal";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(out.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(out / "seq001_synth_tracks.txt"));
  writeFileAtomic(out / "seq001_synth_tracks.txt", "old");
  ExportOptions o;
  o.force = true;
  run(out, "tracks", o);
  EXPECT_EQ(readFileText(out / "keep.txt"), "mine");
  EXPECT_FALSE(readMot(out / "seq001_synth_tracks.txt").empty());
  EXPECT_FALSE(hasTempFiles(out));
  // A file where the folder should be is refused too.
  writeFileAtomic(dir / "file", "x");
  EXPECT_THROW(run(dir / "file", "tracks", o), FormatError);
  EXPECT_THROW(ExportParts::parse("labels,pictures"), InvalidArgument);
  const ExportParts some = ExportParts::parse("video,report");
  EXPECT_TRUE(some.video && some.report && !some.labels && !some.tracks && !some.trajectories);
}

// A pid that no process has any more: a child that has exited and been reaped.
static int deadPid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return static_cast<int>(child);
}

TEST(ExportSequence, AKilledExportsTemporariesDoNotBlockTheNextExport) {
  test::TempDir dir("exstale");
  const auto out = dir / "out";
  std::filesystem::create_directories(out);
  const std::string dead = std::to_string(deadPid());
  writeFileAtomic(out / ("seq001_synth_labels.pkl.tmp-" + dead), "half a pickle");
  writeFileAtomic(out / ("seq001_synth_overlay.mp4.part-" + dead), "half a video");
  const auto r = run(out, "tracks");  // no --force needed: only dead temporaries were there
  EXPECT_FALSE(hasTempFiles(out));
  EXPECT_FALSE(std::filesystem::exists(out / ("seq001_synth_overlay.mp4.part-" + dead)));
  ASSERT_EQ(r.files.size(), 1u);
  // A live writer's temporary (this process) is somebody's work in progress: refused.
  const auto out2 = dir / "out2";
  std::filesystem::create_directories(out2);
  writeFileAtomic(out2 / ("x.pkl.tmp-" + std::to_string(::getpid())), "in progress");
  EXPECT_THROW(run(out2, "tracks"), FormatError);
}

TEST(ExportSequence, CancelLeavesNoHalfVideo) {
  test::TempDir dir("excancel");
  CancellableJobContext job;
  job.cancel();
  EXPECT_THROW(
      exportSequence(test::generatedSequence(), dir / "out", ExportParts::parse("video"), {}, job),
      Cancelled);
  for (const auto& e : std::filesystem::directory_iterator(dir / "out"))
    if (e.path().filename() != kExportIncompleteMarker)
      ADD_FAILURE() << "left behind: " << e.path();
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "out" / kExportIncompleteMarker));
}

// Cancels once progress passes `at` (a part boundary), as a kill would stop the export there.
class CancelAt final : public JobContext {
 public:
  explicit CancelAt(double at) : at_(at) {}
  void reportProgress(double fraction, std::string_view) override {
    if (fraction > at_) cancelled_ = true;
  }
  bool isCancelled() const override { return cancelled_; }

 private:
  double at_;
  bool cancelled_ = false;
};

// An interrupted export says so (a marker naming its finished files) and the next export
// replaces it without --force; a bad input makes no folder at all.
TEST(ExportSequence, AnInterruptedExportIsMarkedAndReplacedByTheNext) {
  test::TempDir dir("exmarker");
  const auto out = dir / "out";
  CancelAt job(0.16);  // after the labels (0..0.15), in the trajectories
  EXPECT_THROW(exportSequence(test::generatedSequence(), out,
                              ExportParts::parse("labels,trajectories"), {}, job),
               Cancelled);
  const auto marker = out / kExportIncompleteMarker;
  ASSERT_TRUE(std::filesystem::is_regular_file(marker));
  const std::string text = readFileText(marker);
  EXPECT_NE(text.find("has not finished"), std::string::npos) << text;
  EXPECT_NE(text.find("seq001_synth_labels.pkl\n"), std::string::npos) << text;
  EXPECT_NE(text.find("seq001_synth_scanner_body.tum\n"), std::string::npos) << text;
  ASSERT_TRUE(std::filesystem::exists(out / "seq001_synth_labels.pkl"));
  const auto r = run(out, "tracks");  // no --force: the interrupted export is replaced
  EXPECT_FALSE(std::filesystem::exists(marker));
  EXPECT_FALSE(std::filesystem::exists(out / "seq001_synth_labels.pkl"));
  ASSERT_EQ(r.files.size(), 1u);
  EXPECT_TRUE(std::filesystem::exists(r.files[0]));
  // Somebody's own file beside an interrupted export is still not ours to remove.
  writeFileAtomic(marker, "this export of x has not finished\nseq001_synth_tracks.txt\n");
  writeFileAtomic(out / "notes.txt", "mine");
  EXPECT_THROW(run(out, "tracks"), FormatError);
  EXPECT_EQ(readFileText(out / "notes.txt"), "mine");
  // Bad input: the folder is not made.
  std::filesystem::create_directories(dir / "bad");
  const auto bad = test::copySequence(dir / "bad");
  std::filesystem::remove(bad / "seq001_synth_labels.pkl");
  NullJobContext null;
  EXPECT_THROW(exportSequence(bad, dir / "never", ExportParts::parse("tracks"), {}, null),
               FormatError);
  EXPECT_FALSE(std::filesystem::exists(dir / "never"));
  // The marker's list names every file a whole export writes (or a rerun would be refused).
  const auto all = run(dir / "all", "all");
  const auto names = exportFileNames("seq001_synth", ExportParts::parse("all"));
  EXPECT_GE(all.files.size(), 7u);
  for (const auto& f : all.files)
    EXPECT_NE(std::find(names.begin(), names.end(), f.filename().string()), names.end()) << f;
  EXPECT_FALSE(std::filesystem::exists(dir / "all" / kExportIncompleteMarker));
}

}  // namespace
}  // namespace s4d
