// `--headless pnp SEQ --pairs FILE [--frame N] [--json]`: lidar2cam from hand-picked 2D-3D
// pairs of one frame. The camera intrinsics come from the sequence's RGB_info (labels, else
// dataset_params.json); --frame is the LiDAR frame (time-sorted index) whose trajectory pose
// holds for the picked video frame.
#include <cmath>
#include <cstdio>
#include <ostream>

#include <nlohmann/json.hpp>

#include "core/base/json_text.h"
#include "core/calib/pnp_solver.h"
#include "core/commands/args.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/labels/dataset_params.h"
#include "core/labels/labels.h"
#include "core/sequence/sequence.h"

namespace s4d::cli {
namespace {

// RGB_info of the sequence: the labels first, then dataset_params.json.
labels::RgbInfo findRgbInfo(const SequenceLayout& layout) {
  if (!layout.labels.empty()) {
    const labels::Labels l = labels::readLabels(layout.labels);
    if (l.rgbInfo && l.rgbInfo->camera.valid()) return *l.rgbInfo;
  }
  if (!layout.datasetParams.empty()) {
    const labels::DatasetParams p = labels::readDatasetParams(layout.datasetParams);
    if (p.rgbInfo && p.rgbInfo->camera.valid()) return *p.rgbInfo;
  }
  throw FormatError(layout.root.string(),
                    "no camera intrinsics: neither the labels nor dataset_params.json hold "
                    "RGB_info with width, height, fx, fy");
}

nlohmann::json matrixJson(const Eigen::Matrix4d& m) {
  nlohmann::json j = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) j.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return j;
}

int runPnp(CommandContext& ctx) {
  ArgParser args;
  args.option("pairs").option("frame");
  args.flag("json");
  args.parse(ctx.args, 1, 1);
  const std::string pairsFile = args.require("pairs");
  const long long frame = args.getInt("frame", 0);

  const auto seq = Sequence::open(args.positional()[0], {}, &ctx.job);
  const Trajectory& traj = seq->lidarTrajectory();
  if (traj.empty())
    throw FormatError(seq->layout().lidarTrajectory.empty()
                          ? seq->layout().root.string()
                          : seq->layout().lidarTrajectory.string(),
                      "no LiDAR trajectory: the frame's pose is needed for lidar2cam");
  if (frame < 0 || frame >= static_cast<long long>(traj.size()))
    throw UsageError("--frame " + std::to_string(frame) + " is outside the trajectory (0.." +
                     std::to_string(traj.size() - 1) + ")");
  const labels::RgbInfo rgb = findRgbInfo(seq->layout());
  const std::vector<calib::Correspondence> pairs = calib::readCorrespondences(pairsFile);
  const TimedPose& pose = traj[static_cast<std::size_t>(frame)];

  calib::PnpResult r;
  try {
    r = calib::solveLidarToCamera(pairs, rgb.camera, pose.isometry());
  } catch (const calib::DegenerateInput& e) {
    throw FormatError(pairsFile, e.what());
  }
  Eigen::Isometry3d previous(rgb.lidarToCamera);
  const double dRot = calib::rotationErrorDeg(previous, r.lidarToCamera);
  const double dTrans = calib::translationError(previous, r.lidarToCamera);

  if (args.has("json")) {
    nlohmann::json j;
    j["frame"] = frame;
    j["frame_time"] = pose.time;
    j["lidar2cam"] = matrixJson(r.lidarToCamera.matrix());
    j["cam_pose"] = matrixJson(r.worldToCamera.matrix());
    j["pairs"] = pairs.size();
    j["inliers"] = r.inlierCount;
    j["inlier_rms_px"] = r.inlierRmsPx;
    j["change_from_rgb_info"] = {{"rotation_deg", dRot}, {"translation_m", dTrans}};
    j["residuals"] = nlohmann::json::array();
    for (std::size_t i = 0; i < r.residuals.size(); ++i) {
      const auto& res = r.residuals[i];
      j["residuals"].push_back({{"pair", i + 1},
                                {"error_px", std::isfinite(res.errorPx) ? res.errorPx : -1.0},
                                {"outlier", res.outlier}});
    }
    ctx.out << jsonText(j, 2) << "\n";
    return kExitOk;
  }
  char buf[256];
  ctx.out << "lidar2cam (frame " << frame << "):\n";
  const Eigen::Matrix4d m = r.lidarToCamera.matrix();
  for (int row = 0; row < 4; ++row) {
    std::snprintf(buf, sizeof buf, "  %12.8f %12.8f %12.8f %12.8f\n", m(row, 0), m(row, 1),
                  m(row, 2), m(row, 3));
    ctx.out << buf;
  }
  std::snprintf(buf, sizeof buf,
                "%d of %zu pairs inliers, RMS %.3f px; change from RGB_info: %.3f deg, %.4f m\n",
                r.inlierCount, pairs.size(), r.inlierRmsPx, dRot, dTrans);
  ctx.out << buf;
  for (std::size_t i = 0; i < r.residuals.size(); ++i) {
    std::snprintf(buf, sizeof buf, "  pair %zu: %.3f px%s\n", i + 1, r.residuals[i].errorPx,
                  r.residuals[i].outlier ? "  OUTLIER" : "");
    ctx.out << buf;
  }
  return kExitOk;
}

}  // namespace

void registerPnpCommand() {
  registerCommand({"pnp", "camera extrinsics (lidar2cam) from 2D-3D pairs picked in one frame",
                   "pnp SEQ --pairs FILE [--frame N] [--json]\n"
                   "  --pairs  text file, one pair per line: u v x y z (pixel, world point); "
                   "'#' comments\n"
                   "  --frame  LiDAR frame index (time order) whose pose holds for the picks "
                   "(default 0)",
                   &runPnp});
}

}  // namespace s4d::cli
