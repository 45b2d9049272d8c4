// The labels skeleton of a raw capture (a light generated 6 s capture with its labels and
// dataset_params removed): synced with the true IMU clock it holds the generator's own IMU
// rows; unsynced, the mocap starts with the first LiDAR frame; R_WI re-frames the body
// rigidly; an accepted refined pose moves its frame's lidar_traj row and points; the file
// loads in Python and through the fit's one input path; bad input names the file.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cached_capture.h"
#include "command_runner.h"
#include "core/base/error.h"
#include "core/body/lbs.h"
#include "core/body/procedural_body.h"
#include "core/fit/fit_input.h"
#include "core/mocap/bvh_to_smpl.h"
#include "core/pipeline/capture_labels.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/sequence/sequence_layout.h"
#include "core/synth/generator.h"
#include "core/synth/synth_options.h"
#include "test_support.h"

namespace s4d::pipeline {
namespace {

namespace fs = std::filesystem;

struct RawCapture {
  s4d::test::TempDir dir{"capture_labels"};
  fs::path seq;
  labels::Labels truthLabels;  // the generator's labels, read before they were removed
  double imuOffset = 0, imuDrift = 0;
};

const RawCapture& raw() {
  static RawCapture* r = [] {
    auto* c = new RawCapture;
    c->seq = test::generateCaptureCached(synth::lightSynthOptions(6.0), c->dir / "seq006_raw")
                 .sequenceDir;
    const SequenceLayout l = discoverSequence(c->seq);
    c->truthLabels = labels::readLabels(l.labels);
    std::ifstream in(l.groundTruthDir / "sync.json");
    const auto j = nlohmann::json::parse(in);
    c->imuOffset = j["imu"]["offset"].get<double>();
    c->imuDrift = j["imu"]["drift"].get<double>();
    for (const fs::path& p : {l.labels, l.labelsMask, l.datasetParams}) fs::remove(p);
    return c;
  }();
  return *r;
}

sync::PiecewiseClock trueImuClock() {
  sync::PiecewiseClock c;
  c.segments.push_back({0.0, sync::ClockModel{raw().imuOffset, raw().imuDrift}});
  return c;
}

CaptureLabelsRequest request(const std::string& out) {
  CaptureLabelsRequest r;
  r.sequence = raw().seq;
  r.out = raw().dir / out;
  return r;
}

TEST(CaptureLabels, SyncedLabelsHoldTheGeneratorsImuRowsAndFeedTheFit) {
  CaptureLabelsRequest r = request("synced_labels.pkl");
  r.mocapClock = trueImuClock();
  NullJobContext job;
  const CaptureLabelsOutcome o = writeCaptureLabels(r, job);
  EXPECT_TRUE(o.synced);
  EXPECT_FALSE(o.placed);
  const labels::Labels L = labels::readLabels(o.out);
  const labels::Labels& truth = raw().truthLabels;
  ASSERT_EQ(o.lidarFrames, truth.frameNum.size());
  ASSERT_EQ(L.totalFrames, std::int64_t(truth.frameNum.size()));
  EXPECT_NEAR(L.framerate, 20.0, 0.05);
  // The true IMU clock covers (nearly) every LiDAR frame, and the rows are the generator's.
  ASSERT_GE(L.frameNum.size() + 2, truth.frameNum.size());
  std::size_t same = 0;
  for (std::size_t k = 0; k < L.frameNum.size(); ++k) {
    const auto i = std::size_t(L.frameNum[k]);
    const auto& a = L.secondPerson.motion.poses[k];
    const auto& b = truth.secondPerson.motion.poses[i];
    double d = 0;
    for (std::size_t q = 0; q < 72; ++q) d = std::max(d, std::abs(a[q] - b[q]));
    if (d < 1e-9 &&
        (L.secondPerson.motion.trans[k] - truth.secondPerson.motion.trans[i]).norm() < 1e-9)
      ++same;
    for (int c = 0; c < 9; ++c)
      EXPECT_NEAR(L.firstPerson.lidarTraj[k][std::size_t(c)],
                  truth.firstPerson.lidarTraj[i][std::size_t(c)], 1e-6);
  }
  EXPECT_GE(double(same), 0.97 * double(L.frameNum.size())) << same;
  EXPECT_EQ(L.secondPerson.trans.size(), L.frameNum.size());
  EXPECT_TRUE(L.firstPerson.motion.poses.empty());
  // The performer's points were segmented (and written where export and sync find them).
  EXPECT_TRUE(fs::is_regular_file(o.humanPoints));
  EXPECT_GE(double(o.pointFrames), 0.8 * double(L.frameNum.size()));

  // Python's pickle + numpy load it with the FORMATS.md shapes.
  const auto py = s4d::test::runPython(
      "import pickle, numpy as np\n"
      "d = pickle.load(open('" +
      o.out.string() +
      "', 'rb'))\n"
      "sp, fp = d['second_person'], d['first_person']\n"
      "n = len(d['frame_num'])\n"
      "assert np.asarray(sp['pose']).shape == (n, 72), np.asarray(sp['pose']).shape\n"
      "assert np.asarray(sp['mocap_trans']).shape == (n, 3)\n"
      "assert np.asarray(fp['lidar_traj']).shape == (n, 9)\n"
      "assert len(sp['point_clouds']) == len(sp['point_frame'])\n"
      "assert all(np.asarray(c).shape[1] == 3 for c in sp['point_clouds'])\n"
      "assert set(sp['point_frame']) <= set(d['frame_num'])\n"
      "print('ok', n, d['total_frames'])\n");
  EXPECT_EQ(py.exitCode, 0) << py.output;
  EXPECT_NE(py.output.find("ok"), std::string::npos) << py.output;
}

TEST(CaptureLabels, TheFitsInputPathReadsTheSkeleton) {
  // The default output lands where discovery (and so fit::loadFitInput) finds it.
  s4d::test::TempDir copy("capture_labels_fit");
  const fs::path seq = copy / "seq006_raw";
  fs::copy(raw().seq, seq, fs::copy_options::recursive);
  CaptureLabelsRequest r;
  r.sequence = seq;
  r.mocapClock = trueImuClock();
  NullJobContext job;
  const CaptureLabelsOutcome o = writeCaptureLabels(r, job);
  EXPECT_EQ(o.out, seq / "seq006_raw_labels.pkl");
  EXPECT_EQ(discoverSequence(seq).labels.filename(), "seq006_raw_labels.pkl");
  fit::FitInputLoadOptions load;
  load.loadScene = false;
  const fit::FitInput in = fit::loadFitInput(seq, load, job);
  ASSERT_EQ(in.frames.size(), o.labelledFrames);
  std::size_t withPoints = 0;
  for (const auto& f : in.frames) withPoints += !f.humanPoints.empty();
  EXPECT_EQ(withPoints, o.pointFrames);
  // The IMU body is where the performer's points are (the synthetic IMU is in the world).
  const BodyModel model = makeProceduralBodyModel();
  const ShapedBody shaped = shapeBody(model, in.betas);
  double worst = 0;
  for (const auto& f : in.frames) {
    if (f.humanPoints.size() < 20) continue;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : f.humanPoints) c += p;
    c /= double(f.humanPoints.size());
    const auto body = evaluateFrame(model, shaped, f.imuPose, f.imuTrans, false);
    const Eigen::Vector3d pelvis = body.joints.row(0).transpose();
    worst = std::max(worst, (c - pelvis).head<2>().norm());
  }
  EXPECT_LT(worst, 0.5);  // metres, horizontal: points on the near side of the body
  // Written again without --force: refused, the file kept.
  EXPECT_THROW(writeCaptureLabels(r, job), InvalidArgument);
}

TEST(CaptureLabels, UnsyncedMotionStartsWithTheFirstLidarFrame) {
  CaptureLabelsRequest r = request("unsynced_labels.pkl");
  NullJobContext job;
  CaptureLabelsOutcome o;
  const labels::Labels L = buildCaptureLabels(r, job, &o);
  EXPECT_FALSE(o.synced);
  ASSERT_FALSE(o.notes.empty());
  EXPECT_NE(o.notes[0].find("not synchronised"), std::string::npos);
  const SmplMotion npz = mocap::readSmplMotionNpz(discoverSequence(raw().seq).imuNpz);
  const auto& traj = raw().truthLabels.firstPerson.lidarTraj;
  for (std::size_t k = 0; k < L.frameNum.size(); k += 7) {
    const auto i = std::size_t(L.frameNum[k]);
    const auto row = std::size_t(std::lround((traj[i][8] - traj[0][8]) * npz.framerate));
    EXPECT_EQ(L.secondPerson.motion.poses[k], npz.poses[row]) << k;
    EXPECT_EQ(L.secondPerson.motion.trans[k], npz.trans[row]) << k;
  }
}

// R_WI (fitted from the IMU trans to the performer's LiDAR centroid) re-frames the body
// rigidly: the pelvis lands at R * trans + t and every joint turns with it, joint' =
// R * (joint - J0) + t, so the pelvis offset J0 of the global orientation is accounted for.
TEST(CaptureLabels, ImuToWorldMovesTheBodyRigidly) {
  CaptureLabelsRequest plain = request("plain.pkl");
  plain.mocapClock = trueImuClock();
  CaptureLabelsRequest placed = plain;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(1.5, -2.0, 0.1);
  placed.imuToWorld = t;
  NullJobContext job;
  CaptureLabelsOutcome o;
  const labels::Labels a = buildCaptureLabels(plain, job);
  const labels::Labels b = buildCaptureLabels(placed, job, &o);
  EXPECT_TRUE(o.placed);
  ASSERT_EQ(a.frameNum, b.frameNum);
  const BodyModel model = makeProceduralBodyModel();
  const ShapedBody shaped = shapeBody(model, a.secondPerson.motion.betas);
  for (std::size_t k = 0; k < a.frameNum.size(); k += 11) {
    const auto ja = evaluateFrame(model, shaped, a.secondPerson.motion.poses[k],
                                  a.secondPerson.motion.trans[k], false);
    const auto jb = evaluateFrame(model, shaped, b.secondPerson.motion.poses[k],
                                  b.secondPerson.motion.trans[k], false);
    for (int j = 0; j < 24; ++j) {
      const Eigen::Vector3d want =
          t * Eigen::Vector3d(ja.joints.row(j).transpose() - shaped.joints.row(0).transpose());
      EXPECT_LT((Eigen::Vector3d(jb.joints.row(j).transpose()) - want).norm(), 1e-6)
          << "frame " << k << " joint " << j;
    }
  }
}

TEST(CaptureLabels, AcceptedRefinedPoseMovesItsRowAndPoints) {
  CaptureLabelsRequest plain = request("unrefined.pkl");
  plain.mocapClock = trueImuClock();
  NullJobContext job;
  const labels::Labels a = buildCaptureLabels(plain, job);
  ASSERT_FALSE(a.secondPerson.pointFrame.empty());
  const std::int64_t frame = a.secondPerson.pointFrame[a.secondPerson.pointFrame.size() / 2];
  std::size_t row = 0;
  while (a.frameNum[row] != frame) ++row;
  const auto& given = a.firstPerson.lidarTraj[row];
  mapping::RefinedPose refined;
  refined.frame = std::size_t(frame);
  refined.pose.translation = Eigen::Vector3d(given[1] + 0.3, given[2], given[3]);
  refined.pose.rotation = Eigen::Quaterniond(given[7], given[4], given[5], given[6]);
  refined.accepted = true;
  CaptureLabelsRequest moved = plain;
  moved.refined = {refined};
  mapping::RefinedPose proposed = refined;  // a proposal that is not accepted changes nothing
  proposed.frame = std::size_t(a.frameNum[0]);
  proposed.accepted = false;
  moved.refined.push_back(proposed);
  CaptureLabelsOutcome o;
  const labels::Labels b = buildCaptureLabels(moved, job, &o);
  EXPECT_EQ(o.refinedFrames, 1u);
  EXPECT_NEAR(b.firstPerson.lidarTraj[row][1], given[1] + 0.3, 1e-9);
  EXPECT_EQ(b.firstPerson.lidarTraj[0], a.firstPerson.lidarTraj[0]);
  std::size_t cloud = 0;
  while (b.secondPerson.pointFrame[cloud] != frame) ++cloud;
  const auto& pa = a.secondPerson.pointClouds[cloud];
  const auto& pb = b.secondPerson.pointClouds[cloud];
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t k = 0; k < pa.size(); ++k)
    EXPECT_LT((pb[k] - pa[k] - Eigen::Vector3f(0.3f, 0, 0)).norm(), 1e-4) << k;
  EXPECT_EQ(b.secondPerson.pointClouds[0], a.secondPerson.pointClouds[0]);
}

TEST(CaptureLabels, ProjectInputsAreReadAndBadEntriesNameTheProject) {
  s4d::test::TempDir dir("capture_labels_project");
  ProjectStore store(dir / "p.s4dproj");
  CaptureLabelsRequest r;
  readProjectInputs(store, r);
  EXPECT_FALSE(r.mocapClock);
  EXPECT_FALSE(r.imuToWorld);
  store.put(annotation_kinds::kClockModel, "mocap", R"({"offset": 12.5, "scale": 1.0001})");
  store.put(annotation_kinds::kImuToWorld, "R_WI",
            R"({"matrix": [0,-1,0, 1,0,0, 0,0,1], "translation": [1, 2, 3]})");
  readProjectInputs(store, r);
  ASSERT_TRUE(r.mocapClock);
  EXPECT_NEAR(r.mocapClock->toMaster(10.0), 1.0001 * 10.0 + 12.5, 1e-9);
  ASSERT_TRUE(r.imuToWorld);
  EXPECT_LT((*r.imuToWorld * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(1, 3, 3)).norm(), 1e-12);
  store.put(annotation_kinds::kClockModel, "mocap", R"({"scale": "fast"})");
  try {
    readProjectInputs(store, r);
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("p.s4dproj"), std::string::npos) << e.what();
  }
}

TEST(CaptureLabels, BadInputNamesTheFile) {
  NullJobContext job;
  // An IMU clock that puts the mocap an hour away covers no LiDAR frame.
  CaptureLabelsRequest r = request("never.pkl");
  r.mocapClock = sync::PiecewiseClock{{{0.0, sync::ClockModel{raw().imuOffset + 3600, 0}}}};
  try {
    writeCaptureLabels(r, job);
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("covers no LiDAR frame"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(r.out));
  // A truncated npz names itself.
  s4d::test::TempDir dir("capture_labels_bad");
  const fs::path npz = dir / "cut.npz";
  const fs::path real = discoverSequence(raw().seq).imuNpz;
  fs::copy_file(real, npz);
  fs::resize_file(npz, fs::file_size(real) / 3);
  r = request("cut.pkl");
  r.motionNpz = npz;
  try {
    writeCaptureLabels(r, job);
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("cut.npz"), std::string::npos) << e.what();
  }
  // No npz at all: the folder is named with the step that makes one.
  const fs::path bare = dir / "seq_bare";
  fs::create_directories(bare);
  r = CaptureLabelsRequest{};
  r.sequence = bare;
  try {
    writeCaptureLabels(r, job);
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("Convert BVH to SMPL"), std::string::npos) << e.what();
  }
}

TEST(CmdMakeLabels, WritesTheLabelsWithTheProjectsClock) {
  s4d::test::TempDir copy("cmd_make_labels");
  const fs::path seq = copy / "seq006_raw";
  fs::copy(raw().seq, seq, fs::copy_options::recursive);
  const fs::path project = copy / "raw.s4dproj";
  {
    ProjectStore store(project);
    store.put(annotation_kinds::kClockModel, "mocap",
              nlohmann::json{{"offset", raw().imuOffset}, {"scale", 1 + raw().imuDrift}}.dump());
  }
  std::string out, err;
  ASSERT_EQ(cli::runNamedCommand("make-labels",
                                 {seq.string(), "--project", project.string(), "--json"}, out, err),
            0)
      << err;
  const auto j = nlohmann::json::parse(out);
  EXPECT_TRUE(j["synced"].get<bool>());
  EXPECT_FALSE(j["imu_placed"].get<bool>());
  EXPECT_GT(j["labelled_frames"].get<int>(), 100);
  EXPECT_TRUE(fs::is_regular_file(seq / "seq006_raw_labels.pkl"));
  // Again without --force: a usage error, nothing replaced; a missing project names itself.
  EXPECT_NE(cli::runNamedCommand("make-labels", {seq.string()}, out, err), 0);
  EXPECT_NE(err.find("--force"), std::string::npos) << err;
  EXPECT_NE(
      cli::runNamedCommand(
          "make-labels", {seq.string(), "--force", "--project", "/nonexistent.s4dproj"}, out, err),
      0);
  EXPECT_NE(err.find("nonexistent.s4dproj"), std::string::npos) << err;
}

}  // namespace
}  // namespace s4d::pipeline
