// `--headless fit SEQ [--segment START:END] [--k N] [--preset FILE|NAME] [--model NPZ]
// [--method joint|icp] [--out FILE.npz] [--project FILE] [--json]`: fits the performer's
// global translation, orientation and body pose to the LiDAR human points, segment by
// segment, and
// reports losses, times and, when SEQ/ground_truth exists, the errors before and after.
#include <filesystem>
#include <optional>
#include <ostream>

#include <nlohmann/json.hpp>

#include "core/base/json_text.h"
#include "core/calib/stored_calibration.h"
#include "core/commands/args.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/eval/joint_metrics.h"
#include "core/fit/fit_input.h"
#include "core/fit/fit_options.h"
#include "core/fit/fit_presets.h"
#include "core/fit/icp_baseline.h"
#include "core/fit/segment_camera.h"
#include "core/fit/sequence_fitter.h"
#include "core/npz/npz.h"
#include "core/pipeline/fit_records.h"
#include "core/pipeline/fit_run.h"
#include "core/pipeline/ground_truth.h"
#include "core/pipeline/scene_layer_data.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"

namespace s4d::cli {
namespace {
namespace fs = std::filesystem;

const char* kUsage =
    "fit SEQ [--segment START:END] [--k N] [--preset FILE|NAME] [--model NPZ] [--method "
    "joint|icp]\n"
    "        [--out FILE.npz] [--project FILE [--accept]] [--threads N] [--refine-camera] "
    "[--json]\n"
    "  Fits the performer's global translation, orientation and body pose (legs and spine by\n"
    "  default, preset pose_mode) near the IMU's to the human points of <seq>_labels.pkl with the "
    "scene map for foot contact, k LiDAR\n"
    "  frames per segment (default 100). START:END are frame indices (inclusive, default all).\n"
    "  --method icp runs the per-frame rigid ICP baseline instead. --preset reads FitOptions\n"
    "  as JSON, or YAML when FILE ends in .yaml/.yml (or names a built-in preset: default,\n"
    "  fast, accurate). --out writes poses (n,72), "
    "trans (n,3), frames (n,) as npz. --project stores\n"
    "  fit.segment, fit.result (state pending, input fingerprint) and fit.motion per segment\n"
    "  (as one undoable command each); --accept then accepts each segment of this run that\n"
    "  converged (a failed segment, listed with its reason, never is); the project's human.points "
    "edits (removed and added\n"
    "  points, invalid frames) apply to the fit's points. --refine-camera refines the camera\n"
    "  extrinsic per video frame of each segment (RGB_frames keypoints and box against the\n"
    "  fitted body, from cam_pose re-based on the project's lidar2cam) and reports the keypoint "
    "error before and\n"
    "  after (stored in fit.result with --project). With\n"
    "  SEQ/ground_truth/smpl_gt.npz, prints G-MPJPE and MPJPE (mm) of the IMU and the fit.";

struct Range {
  int first = 0, last = -1;
};

Range parseSegment(const std::string& text, int frames) {
  Range r{0, frames - 1};
  if (text.empty()) return r;
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw UsageError("--segment must be START:END");
  try {
    r.first = std::stoi(text.substr(0, colon));
    r.last = std::stoi(text.substr(colon + 1));
  } catch (const std::exception&) {
    throw UsageError("--segment must be START:END with integers");
  }
  if (r.first < 0 || r.last >= frames || r.first > r.last)
    throw UsageError("--segment " + text + " outside the " + std::to_string(frames) + " frames");
  return r;
}

SmplMotion slice(const SmplMotion& m, int first, int last) {
  SmplMotion s;
  s.betas = m.betas;
  s.poses.assign(m.poses.begin() + first, m.poses.begin() + last + 1);
  s.trans.assign(m.trans.begin() + first, m.trans.begin() + last + 1);
  return s;
}

void writeMotionNpz(const fs::path& file, const std::vector<SmplPose>& poses,
                    const std::vector<Eigen::Vector3d>& trans, const std::vector<std::int64_t>& ids,
                    int first) {
  std::vector<double> p, t;
  std::vector<std::int64_t> frames;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    p.insert(p.end(), poses[i].begin(), poses[i].end());
    t.insert(t.end(), {trans[i].x(), trans[i].y(), trans[i].z()});
    frames.push_back(ids.empty() ? first + static_cast<std::int64_t>(i) : ids[first + i]);
  }
  const std::uint64_t n = poses.size();
  NpzWriter npz(file);
  npz.add("poses", NpyArray::fromValues<double>({n, 72}, p));
  npz.add("trans", NpyArray::fromValues<double>({n, 3}, t));
  npz.add("frames", NpyArray::fromValues<std::int64_t>({n}, frames));
  npz.close();
}

int run(CommandContext& ctx) {
  ArgParser args;
  args.option("segment").option("k").option("preset").option("model").option("method");
  args.option("out").option("project").option("threads").flag("json").flag("refine-camera");
  args.flag("accept");
  args.parse(ctx.args, 1, 1);
  const fs::path seq = args.positional()[0];
  if (args.has("accept") && !args.has("project")) throw UsageError("--accept needs --project");
  fit::FitOptions options;
  if (args.has("preset")) options = fit::resolveFitPreset(args.get("preset"));
  options.segmentFrames = static_cast<int>(args.getInt("k", options.segmentFrames));
  options.threads = static_cast<int>(args.getInt("threads", options.threads));
  if (options.overlapFrames >= options.segmentFrames)
    options.overlapFrames = options.segmentFrames / 5;
  try {
    options.check();
  } catch (const InvalidArgument& e) {
    throw UsageError(e.what());
  }
  const std::string method = args.get("method", "joint");
  if (method != "joint" && method != "icp") throw UsageError("--method must be joint or icp");

  fit::FitInputLoadOptions load;
  load.modelNpz = args.get("model");
  SubJobContext loadJob(ctx.job, 0.0, 0.1);
  fit::FitInput input = fit::loadFitInput(seq, load, loadJob);
  std::optional<ProjectStore> store;
  fit::PointEditStats edits;
  if (args.has("project")) {
    store.emplace(args.get("project"));
    edits = fit::applyHumanPointEdits(input, pipeline::readHumanPointEdits(*store),
                                      fit::sequenceLidarFrameLoader(seq), store->file().string());
  }
  const Range range = parseSegment(args.get("segment"), static_cast<int>(input.frames.size()));
  SubJobContext fitJob(ctx.job, 0.1, 1.0);

  // The truth, when the sequence has one: each record's errors and the report's.
  const fs::path truthFile = pipeline::groundTruthFile(seq);
  std::optional<SmplMotion> fullTruth;
  if (fs::exists(truthFile)) {
    std::string why;
    fullTruth = pipeline::truthOnFitFrames(pipeline::readGroundTruth(truthFile), input, &why);
    if (!fullTruth) throw FormatError(truthFile.string(), why);
  }
  pipeline::FitRunRequest request;
  request.first = range.first;
  request.last = range.last;
  request.method = method;
  request.options = options;
  request.fingerprint = store ? pipeline::fitInputFingerprint(seq, &*store) : std::string();
  request.truth = fullTruth ? &*fullTruth : nullptr;
  pipeline::FitRun run = pipeline::runFit(input, request, fitJob);
  const std::vector<fit::FitResult>& segments = run.fit.segments;
  const std::vector<SmplPose>& poses = run.fit.poses;
  const std::vector<Eigen::Vector3d>& trans = run.fit.trans;
  const double seconds = run.fit.seconds;

  // Camera refinement per segment, on the joined motion.
  std::vector<fit::SegmentCameraResult> cameras;
  if (args.has("refine-camera")) {
    fit::VideoFitInput video = fit::loadVideoFitInput(seq);
    // Start from the project's calibration when it has one (calib.extrinsics lidar2cam).
    if (store)
      if (const auto e = calib::readStoredExtrinsics(*store))
        fit::rebaseVideoCalibration(video, e->lidarToCamera);
    for (const auto& s : segments)
      cameras.push_back(fit::refineSegmentCamera(video, input, poses, trans, range.first, s.first,
                                                 s.last, {}, ctx.job));
  }

  nlohmann::json report = {{"sequence", seq.string()}, {"method", method},
                           {"first", range.first},     {"last", range.last},
                           {"seconds", seconds},       {"segments", nlohmann::json::array()}};
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const auto& s = segments[i];
    report["segments"].push_back({{"first", s.first},
                                  {"last", s.last},
                                  {"state", s.failed() ? "failed" : "converged"},
                                  {"termination", s.termination},
                                  {"seconds", s.seconds},
                                  {"iterations", s.iterations},
                                  {"initial", pipeline::lossTermsJson(s.initial)},
                                  {"final", pipeline::lossTermsJson(s.final)}});
    if (s.failed()) report["segments"].back()["failure"] = s.failure;
    if (i < cameras.size())
      report["segments"].back()["camera"] = {
          {"video_frames", cameras[i].videoFrames.size()},
          {"refined_frames", cameras[i].refinedFrames},
          {"gated_frames", cameras[i].gatedFrames},
          {"keypoint_rms_px_before", cameras[i].keypointRmsBefore},
          {"keypoint_rms_px_after", cameras[i].keypointRmsAfter}};
  }
  if (fullTruth) {
    SmplMotion truth = *fullTruth;
    truth = slice(truth, range.first, range.last);
    truth.betas = input.betas;
    SmplMotion imu, fitted;
    imu.betas = fitted.betas = input.betas;
    for (int i = range.first; i <= range.last; ++i) {
      imu.poses.push_back(input.frames[i].imuPose);
      imu.trans.push_back(input.frames[i].imuTrans);
    }
    fitted.poses = poses;
    fitted.trans = trans;
    const auto before = eval::compareMotions(*input.model, imu, truth, false);
    const auto after = eval::compareMotions(*input.model, fitted, truth, false);
    report["ground_truth"] = {
        {"imu", {{"g_mpjpe_mm", before.meanGlobalMpjpe}, {"mpjpe_mm", before.meanMpjpe}}},
        {"fit", {{"g_mpjpe_mm", after.meanGlobalMpjpe}, {"mpjpe_mm", after.meanMpjpe}}}};
  }
  if (args.has("out")) {
    writeMotionNpz(args.get("out"), poses, trans, input.frameIds, range.first);
    report["out"] = args.get("out");
  }
  if (args.has("project")) {
    UndoStack undo(*store);
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const auto& s = segments[i];
      pipeline::FitRecord& record = run.records[i];
      if (i < cameras.size()) {
        record.cameraFrames = cameras[i].videoFrames;
        for (const auto& c : cameras[i].frames)
          record.cameraPoses.push_back(c.worldToCamera.matrix());
        record.cameraRmsBefore = cameras[i].keypointRmsBefore;
        record.cameraRmsAfter = cameras[i].keypointRmsAfter;
      }
      undo.push(pipeline::storeFitRecordCommand(record));
      // --accept takes the segments of this run that converged (one more undo step each).
      if (args.has("accept") && !s.failed()) {
        undo.push(pipeline::setFitStateCommand(*store, record.key, "accepted"));
        report["segments"][i]["accepted"] = true;
      }
      report["segments"][i]["key"] = record.key;
    }
    report["project"] = store->file().string();
    report["point_edits"] = {{"frames", edits.framesEdited},
                             {"invalid_frames", edits.framesInvalid},
                             {"points_removed", edits.pointsRemoved},
                             {"points_added", edits.pointsAdded}};
  }

  int failedSegments = 0;
  for (const auto& s : segments) failedSegments += s.failed() ? 1 : 0;
  report["failed_segments"] = failedSegments;
  if (failedSegments > 0)
    ctx.err << "warning: " << failedSegments << " of " << segments.size()
            << " segment(s) failed; they keep the IMU motion and cannot be accepted\n";
  if (args.has("json")) {
    ctx.out << jsonText(report, 2) << "\n";
    return kExitOk;
  }
  ctx.out << seq.string() << ": " << method << " fit of frames " << range.first << ".."
          << range.last << " in " << seconds << " s\n";
  for (const auto& s : report["segments"])
    ctx.out << "  segment " << s["first"] << ".." << s["last"] << ": "
            << (s.contains("failure") ? "FAILED (" + s["failure"].get<std::string>() + "), " : "")
            << s["seconds"] << " s, " << s["iterations"] << " iterations, loss "
            << s["initial"]["total"] << " -> " << s["final"]["total"]
            << (s.value("accepted", false) ? ", accepted" : "")
            << (s.contains("camera")
                    ? ", camera keypoints " + s["camera"]["keypoint_rms_px_before"].dump() +
                          " -> " + s["camera"]["keypoint_rms_px_after"].dump() + " px"
                    : std::string())
            << "\n";
  if (report.contains("ground_truth")) {
    const auto& g = report["ground_truth"];
    ctx.out << "vs ground truth: G-MPJPE " << g["imu"]["g_mpjpe_mm"] << " mm (IMU) -> "
            << g["fit"]["g_mpjpe_mm"] << " mm (fit); MPJPE " << g["imu"]["mpjpe_mm"] << " -> "
            << g["fit"]["mpjpe_mm"] << " mm\n";
  }
  if (args.has("out")) ctx.out << "wrote " << args.get("out") << "\n";
  return kExitOk;
}

}  // namespace

void registerFitCommand() {
  registerCommand(
      {"fit", "fit the performer's motion to the LiDAR human points (joint fit)", kUsage, &run});
}

}  // namespace s4d::cli
