// Current motion (accepted fits over the IMU motion) and its evaluation against the
// generator's ground truth, checked against errors computed here from the truth's own
// joints (ground_truth/smpl_gt.npz) and hand-written evo formulas.

#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/body/lbs.h"
#include "core/export/motion_eval.h"
#include "core/export/motion_sources.h"
#include "core/labels/labels.h"
#include "core/npz/npz.h"
#include "core/pipeline/current_motion.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "generated_sequence.h"
#include "test_support.h"

namespace s4d {
namespace {

namespace ak = annotation_kinds;

struct Loaded {
  labels::Labels labels;
  FramedMotion truth;
  std::vector<JointMatrix> truthJoints;  // from smpl_gt.npz "joints", not re-posed here
};

const Loaded& loaded() {
  static const Loaded l = [] {
    Loaded x;
    const auto seq = test::generatedSequence();
    x.labels = labels::readLabels(seq / "seq001_synth_labels.pkl");
    x.truth = readReferenceMotion(discoverSequence(seq), "ground_truth");
    const NpyArray j = NpzReader(seq / "ground_truth" / "smpl_gt.npz").read("joints");
    const auto v = j.toDoubles();
    x.truthJoints.resize(j.dim(0));
    for (std::size_t f = 0; f < x.truthJoints.size(); ++f)
      for (int k = 0; k < 24; ++k)
        for (int c = 0; c < 3; ++c) x.truthJoints[f](k, c) = v[(f * 24 + k) * 3 + c];
    return x;
  }();
  return l;
}

nlohmann::json rows(const std::vector<SmplPose>& p, std::size_t first, std::size_t n) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = first; i < first + n; ++i)
    out.push_back(std::vector<double>(p[i].begin(), p[i].end()));
  return out;
}
nlohmann::json rows(const std::vector<Eigen::Vector3d>& t, std::size_t first, std::size_t n) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = first; i < first + n; ++i) out.push_back({t[i].x(), t[i].y(), t[i].z()});
  return out;
}

// Stores segment `id` (first..last = ground truth) with the given fit state.
void putTruthSegment(ProjectStore& store, const std::string& id, std::size_t first,
                     std::size_t last, const std::string& state) {
  const auto& gt = loaded().truth.motion;
  const std::size_t n = last - first + 1;
  store.put(ak::kFitResult, id, nlohmann::json{{"state", state}}.dump());
  store.put(ak::kFitMotion, id,
            nlohmann::json{{"first", first},
                           {"last", last},
                           {"poses", rows(gt.poses, first, n)},
                           {"trans", rows(gt.trans, first, n)},
                           {"method", "joint"}}
                .dump());
}

TEST(CurrentMotion, WithoutProjectIsTheImuMotionOfTheLabels) {
  const auto& l = loaded().labels;
  const pipeline::CurrentMotion m = pipeline::currentMotion(l, nullptr);
  ASSERT_EQ(m.motion.size(), l.frameNum.size());
  EXPECT_EQ(m.motion.poses, l.secondPerson.motion.poses);
  EXPECT_EQ(m.fittedFrames(), 0u);
  EXPECT_EQ(m.acceptedSegments, 0);
}

TEST(CurrentMotion, AcceptedSegmentsReplaceTheImuFramesPendingOnesDoNot) {
  test::TempDir dir("cm");
  ProjectStore store(dir / "p.s4dproj");
  putTruthSegment(store, "a", 10, 29, "accepted");
  putTruthSegment(store, "b", 40, 49, "pending");
  putTruthSegment(store, "c", 60, 64, "rejected");
  const auto& l = loaded().labels;
  const auto& gt = loaded().truth.motion;
  const pipeline::CurrentMotion m = pipeline::currentMotion(l, &store);
  EXPECT_EQ(m.acceptedSegments, 1);
  EXPECT_EQ(m.fittedFrames(), 20u);
  for (std::size_t i = 0; i < m.motion.size(); ++i) {
    const bool fitted = i >= 10 && i <= 29;
    EXPECT_EQ(m.motion.poses[i], fitted ? gt.poses[i] : l.secondPerson.motion.poses[i]) << i;
    EXPECT_EQ(m.segmentOfFrame[i], fitted ? "a" : "") << i;
  }
}

TEST(CurrentMotion, MalformedAcceptedFitIsAFormatErrorNamingTheProject) {
  test::TempDir dir("cmbad");
  const auto file = dir / "bad.s4dproj";
  ProjectStore store(file);
  store.put(ak::kFitResult, "x", R"({"state":"accepted"})");
  auto expectBad = [&](const std::string& motion, const std::string& problem) {
    store.put(ak::kFitMotion, "x", motion);
    try {
      pipeline::currentMotion(loaded().labels, &store);
      FAIL() << "no error for " << motion;
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.s4dproj"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
    }
  };
  expectBad(R"({"first":0,"last":1,"poses":[[0]],"trans":[[0,0,0],[0,0,0]]})", "poses");
  expectBad(R"({"first":0,"last":9999,"poses":[],"trans":[]})", "outside");
  expectBad(R"({"first":2,"last":2,"trans":[[0,0,0]]})", "missing");
  expectBad(R"({"first":"a","last":2})", "integer");
  store.erase(ak::kFitMotion, "x");
  expectBad(R"(null)", "x");
}

struct HandErrors {
  double gMean = 0, mpjpeMean = 0;
  std::vector<double> g, ate, rpe;
};

// G-MPJPE, MPJPE, ATE (no alignment) and RPE (delta 1, translation part) written out.
HandErrors handErrors(const SmplMotion& est) {
  const auto& truth = loaded().truthJoints;
  const auto& gt = loaded().truth.motion;
  LbsOptions o;
  o.withVertices = false;
  const auto joints = evaluateMotion(test::proceduralModel(), est, o).joints;
  HandErrors h;
  auto pose = [](const SmplPose& p, const Eigen::Vector3d& at) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = rodrigues(Eigen::Vector3d(p[0], p[1], p[2]));
    t.translation() = at;
    return t;
  };
  for (std::size_t f = 0; f < joints.size(); ++f) {
    double g = 0, m = 0;
    for (int k = 0; k < 24; ++k) {
      g += (joints[f].row(k) - truth[f].row(k)).norm();
      m += ((joints[f].row(k) - joints[f].row(0)) - (truth[f].row(k) - truth[f].row(0))).norm();
    }
    h.g.push_back(1000 * g / 24);
    h.gMean += h.g.back() / joints.size();
    h.mpjpeMean += 1000 * m / 24 / joints.size();
    h.ate.push_back((joints[f].row(0) - truth[f].row(0)).norm());
    if (f > 0) {
      const auto Q = pose(gt.poses[f - 1], truth[f - 1].row(0).transpose()).inverse() *
                     pose(gt.poses[f], truth[f].row(0).transpose());
      const auto P = pose(est.poses[f - 1], joints[f - 1].row(0).transpose()).inverse() *
                     pose(est.poses[f], joints[f].row(0).transpose());
      h.rpe.push_back((Q.inverse() * P).translation().norm());
    }
  }
  return h;
}

double rmse(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / v.size());
}

FramedMotion imuEstimate(ProjectStore* store = nullptr) {
  const auto& l = loaded().labels;
  return {pipeline::currentMotion(l, store).motion, l.frameNum, "imu"};
}

TEST(MotionEval, ImuMotionAgainstGroundTruthMatchesHandComputedErrors) {
  const FramedMotion est = imuEstimate();
  const MotionEvalResult r =
      evaluateMotion(test::proceduralModel(), est, loaded().truth, MotionEvalOptions{});
  ASSERT_EQ(r.frameIds.size(), est.motion.size());
  const HandErrors h = handErrors(est.motion);
  EXPECT_NEAR(r.globalMpjpe.mean, h.gMean, 1e-6);
  EXPECT_NEAR(r.mpjpe.mean, h.mpjpeMean, 1e-6);
  EXPECT_NEAR(r.ate.statistics.rmse, rmse(h.ate), 1e-9);
  ASSERT_EQ(r.rpe.errors.size(), h.rpe.size());
  EXPECT_NEAR(r.rpe.statistics.rmse, rmse(h.rpe), 1e-9);
  EXPECT_NEAR(r.rpe.statistics.max, *std::max_element(h.rpe.begin(), h.rpe.end()), 1e-9);
  // The IMU view drifts: errors are real, not zero (and not absurd).
  EXPECT_GT(r.globalMpjpe.mean, 5.0);
  EXPECT_LT(r.globalMpjpe.mean, 2000.0);
  EXPECT_GE(r.paMpjpe.mean, 0.0);
  EXPECT_LE(r.paMpjpe.mean, r.mpjpe.mean + 1e-9);
}

TEST(MotionEval, AcceptedGroundTruthSegmentZeroesItsFramesAndNothingElse) {
  const auto& model = test::proceduralModel();
  const MotionEvalResult before = evaluateMotion(model, imuEstimate(), loaded().truth, {});
  test::TempDir dir("evalfit");
  ProjectStore store(dir / "p.s4dproj");
  putTruthSegment(store, "seg", 20, 59, "accepted");
  const MotionEvalResult after = evaluateMotion(model, imuEstimate(&store), loaded().truth, {});
  ASSERT_EQ(after.body.globalMpjpe.size(), before.body.globalMpjpe.size());
  double expectedSum = 0;
  for (std::size_t i = 0; i < after.body.globalMpjpe.size(); ++i) {
    if (i >= 20 && i <= 59) {
      EXPECT_NEAR(after.body.globalMpjpe[i], 0.0, 1e-6) << i;
      EXPECT_NEAR(after.ate.errors[i], 0.0, 1e-9) << i;
    } else {
      EXPECT_DOUBLE_EQ(after.body.globalMpjpe[i], before.body.globalMpjpe[i]) << i;
      expectedSum += before.body.globalMpjpe[i];
    }
  }
  EXPECT_NEAR(after.globalMpjpe.mean, expectedSum / after.body.globalMpjpe.size(), 1e-6);
  EXPECT_LT(after.globalMpjpe.mean, before.globalMpjpe.mean);
}

TEST(MotionEval, FramesPairByIdAndByIndex) {
  FramedMotion a, b;
  a.motion.poses.resize(5);
  a.motion.trans.resize(5);
  b.motion = a.motion;
  b.motion.poses.resize(3);
  b.motion.trans.resize(3);
  FramePairs p = pairMotionFrames(a, b);  // no ids: common prefix
  EXPECT_EQ(p.estimate, (std::vector<std::size_t>{0, 1, 2}));
  a.frameIds = {10, 11, 12, 13, 14};
  b.frameIds = {14, 12, 99};
  p = pairMotionFrames(a, b);
  EXPECT_EQ(p.estimate, (std::vector<std::size_t>{2, 4}));
  EXPECT_EQ(p.reference, (std::vector<std::size_t>{1, 0}));
  EXPECT_THROW(evaluateMotion(test::proceduralModel(), a, b, {}), InvalidArgument);
}

TEST(MotionEval, GlamrResultAgainstAGeneratedSequence) {
  // The real GLAMR pickle has 203 frames (30 fps video); the walking sequence has 203 LiDAR
  // frames too: frames pair by index.
  const auto file = test::sharedTestData() / "smpl" / "glamr_running_seed1.pkl";
  const FramedMotion est = readEstimateMotion("glamr:" + file.string());
  ASSERT_EQ(est.motion.size(), 203u);
  const auto seq = test::walkingSequence();
  const FramedMotion truth = readReferenceMotion(discoverSequence(seq), "ground_truth");
  const auto& model = test::proceduralModel();
  const std::size_t n = std::min<std::size_t>(203, truth.motion.size());
  EXPECT_GE(n, 200u);
  MotionEvalOptions o;
  o.alignment = eval::TrajectoryAlignment::Sim3;
  const MotionEvalResult sim = evaluateMotion(model, est, truth, o);
  o.alignment = eval::TrajectoryAlignment::Se3;
  const MotionEvalResult se = evaluateMotion(model, est, truth, o);
  EXPECT_EQ(sim.frameIds.size(), n);
  EXPECT_EQ(sim.estimateFrames, 203u);
  EXPECT_GT(sim.alignment.scale, 0.0);
  EXPECT_NE(sim.alignment.scale, 1.0);
  EXPECT_DOUBLE_EQ(se.alignment.scale, 1.0);
  // Sim(3) has one more freedom than SE(3): its least-squares ATE cannot be larger.
  EXPECT_LE(sim.ate.statistics.rmse, se.ate.statistics.rmse + 1e-12);
  // Umeyama by hand on the pelvis positions (the truth's from smpl_gt.npz joints)
  // reproduces the alignment and the ATE.
  LbsOptions lo;
  lo.withVertices = false;
  SmplMotion prefix = est.motion;
  prefix.poses.resize(n);
  prefix.trans.resize(n);
  const auto ej = evaluateMotion(model, prefix, lo).joints;
  const NpyArray tj = NpzReader(seq / "ground_truth" / "smpl_gt.npz").read("joints");
  const auto tv = tj.toDoubles();
  eval::PointRows src(n, 3), dst(n, 3);
  for (std::size_t i = 0; i < n; ++i) {
    src.row(i) = ej[i].row(0);
    dst.row(i) = Eigen::RowVector3d(tv[i * 72], tv[i * 72 + 1], tv[i * 72 + 2]);
  }
  const auto u = eval::umeyamaAlignment(src, dst, true);
  EXPECT_NEAR(u.scale, sim.alignment.scale, 1e-9);
  double sse = 0, gSum = 0;
  for (std::size_t i = 0; i < n; ++i)
    sse += (u.apply(src.row(i).transpose()) - dst.row(i).transpose()).squaredNorm();
  EXPECT_NEAR(sim.ate.statistics.rmse, std::sqrt(sse / n), 1e-6);
  // G-MPJPE on the aligned joints, by hand.
  for (std::size_t i = 0; i < n; ++i) {
    double g = 0;
    for (int k = 0; k < 24; ++k) {
      const Eigen::Vector3d t(tv[i * 72 + 3 * k], tv[i * 72 + 3 * k + 1], tv[i * 72 + 3 * k + 2]);
      g += (u.apply(ej[i].row(k).transpose()) - t).norm();
    }
    gSum += 1000 * g / 24;
  }
  EXPECT_NEAR(sim.globalMpjpe.mean, gSum / n, 1e-5);
}

TEST(MotionEval, PelvisOnALineHasNoSimilarityAlignment) {
  // The 6 s sequence only jumps in place: Sim(3) is undefined and said so.
  const auto file = test::sharedTestData() / "smpl" / "glamr_running_seed1.pkl";
  MotionEvalOptions o;
  o.alignment = eval::TrajectoryAlignment::Sim3;
  EXPECT_THROW(evaluateMotion(test::proceduralModel(), readEstimateMotion("glamr:" + file.string()),
                              loaded().truth, o),
               InvalidArgument);
}

TEST(MotionSources, BadReferenceFilesAreFormatErrorsNamingTheFile) {
  test::TempDir dir("badref");
  const auto layout = discoverSequence(test::generatedSequence());
  auto expectBad = [&](const std::filesystem::path& file) {
    try {
      readReferenceMotion(layout, file.string());
      FAIL() << file;
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(file.filename().string()), std::string::npos)
          << e.what();
    }
  };
  {
    NpzWriter w(dir / "shape.npz");
    w.add("poses", NpyArray::fromValues<double>({2, 71}, std::vector<double>(142, 0.0)));
    w.add("trans", NpyArray::fromValues<double>({2, 3}, std::vector<double>(6, 0.0)));
    w.close();
  }
  expectBad(dir / "shape.npz");
  {
    std::vector<double> p(144, 0.0);
    p[5] = std::nan("");
    NpzWriter w(dir / "nan.npz");
    w.add("poses", NpyArray::fromValues<double>({2, 72}, p));
    w.add("trans", NpyArray::fromValues<double>({2, 3}, std::vector<double>(6, 0.0)));
    w.close();
  }
  expectBad(dir / "nan.npz");
  {
    NpzWriter w(dir / "notrans.npz");
    w.add("poses", NpyArray::fromValues<double>({2, 72}, std::vector<double>(144, 0.0)));
    w.close();
  }
  expectBad(dir / "notrans.npz");
  {
    const auto bytes = readFileBytes(dir / "nan.npz");
    writeFileAtomic(dir / "cut.npz", std::string_view(reinterpret_cast<const char*>(bytes.data()),
                                                      bytes.size() / 2));
  }
  expectBad(dir / "cut.npz");
  // The generated labels have no opt_pose: not a reference.
  expectBad(test::generatedSequence() / "seq001_synth_labels.pkl");
  EXPECT_THROW(readReferenceMotion(layout, "whatever"), InvalidArgument);
  EXPECT_THROW(readEstimateMotion("vibe:x.pkl"), InvalidArgument);
  EXPECT_THROW(readEstimateMotion("glamr:" + (dir / "missing.pkl").string()), FormatError);
}

}  // namespace
}  // namespace s4d
