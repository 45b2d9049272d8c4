// `--headless calibrate-intrinsics (--images DIR | --video FILE [--stride N]) --board 9x6
//  --square METRES [--json]`: camera intrinsics from chessboard views.
#include <cstdio>
#include <ostream>

#include <nlohmann/json.hpp>

#include "core/base/json_text.h"
#include "core/calib/intrinsics_calibration.h"
#include "core/commands/args.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"

namespace s4d::cli {
namespace {

// "9x6" -> (9, 6); anything else is a usage error.
void parseBoard(const std::string& text, calib::ChessboardOptions& o) {
  int x = 0, y = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &x, &y, &tail) != 2 || x < 2 || y < 2)
    throw UsageError("--board wants inner corners as WxH (e.g. 9x6), got '" + text + "'");
  o.cornersX = x;
  o.cornersY = y;
}

nlohmann::json toJson(const calib::IntrinsicsCalibration& c) {
  const CameraIntrinsics& k = c.camera;
  nlohmann::json j;
  j["width"] = k.width;
  j["height"] = k.height;
  j["intrinsics"] = {k.fx, k.fy, k.cx, k.cy};
  j["dist"] = {k.dist[0], k.dist[1], k.dist[2], k.dist[3], k.dist[4]};
  j["rms_error_px"] = c.rmsErrorPx;
  j["used_views"] = c.usedViewCount();
  j["views"] = nlohmann::json::array();
  for (const auto& v : c.views) {
    nlohmann::json e = {{"name", v.name},
                        {"status", calib::viewStatusName(v.status)},
                        {"board_found", !v.corners.empty()}};
    if (!v.reason.empty()) e["reason"] = v.reason;
    if (v.rmsErrorPx >= 0) e["rms_error_px"] = v.rmsErrorPx;
    if (v.tiltDeg >= 0) e["tilt_deg"] = v.tiltDeg;
    j["views"].push_back(e);
  }
  j["coverage"] = {{"corners_per_cell", c.coverage.cornersPerCell},
                   {"frontal_views", c.coverage.frontalViews},
                   {"tilted_views", c.coverage.tiltedViews},
                   {"tilted_towards_right_down_left_up", c.coverage.tiltedTowards},
                   {"hints", c.coverage.hints}};
  return j;
}

void printText(std::ostream& out, const calib::IntrinsicsCalibration& c) {
  const CameraIntrinsics& k = c.camera;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "camera %dx%d  fx %.3f fy %.3f cx %.3f cy %.3f\n"
                "dist k1 %.6f k2 %.6f p1 %.6f p2 %.6f k3 %.6f\n"
                "RMS %.4f px over %d views\n",
                k.width, k.height, k.fx, k.fy, k.cx, k.cy, k.dist[0], k.dist[1], k.dist[2],
                k.dist[3], k.dist[4], c.rmsErrorPx, c.usedViewCount());
  out << buf;
  for (const auto& v : c.views) {
    out << "  " << v.name << ": " << calib::viewStatusName(v.status);
    if (v.rmsErrorPx >= 0) {
      std::snprintf(buf, sizeof buf, "  rms %.3f px  tilt %.1f deg", v.rmsErrorPx, v.tiltDeg);
      out << buf;
    }
    if (!v.reason.empty()) out << "  (" << v.reason << ")";
    out << "\n";
  }
  out << "coverage (corners per region, rows top to bottom):\n";
  for (int r = 0; r < 3; ++r) {
    std::snprintf(buf, sizeof buf, "  %6d %6d %6d\n", c.coverage.cornersPerCell[r * 3],
                  c.coverage.cornersPerCell[r * 3 + 1], c.coverage.cornersPerCell[r * 3 + 2]);
    out << buf;
  }
  out << "  " << c.coverage.frontalViews << " frontal, " << c.coverage.tiltedViews
      << " tilted views\n";
  for (const auto& h : c.coverage.hints) out << "  hint: " << h << "\n";
}

int runCalibrateIntrinsics(CommandContext& ctx) {
  ArgParser args;
  args.option("images").option("video").option("stride").option("board").option("square");
  args.flag("json");
  args.parse(ctx.args, 0, 0);
  if (args.has("images") == args.has("video"))
    throw UsageError("give exactly one of --images DIR or --video FILE");
  if (args.has("stride") && !args.has("video")) throw UsageError("--stride goes with --video");
  calib::ChessboardOptions options;
  parseBoard(args.require("board"), options);
  args.require("square");
  options.squareSize = args.getDouble("square", 0);
  try {
    options.check();
  } catch (const InvalidArgument& e) {
    throw UsageError(e.what());
  }
  calib::IntrinsicsCalibration result;
  if (args.has("images")) {
    result = calib::calibrateFromImageFolder(args.get("images"), options, ctx.job);
  } else {
    const long long stride = args.getInt("stride", 1);
    if (stride < 1 || stride > 1000000) throw UsageError("--stride must be a positive integer");
    result =
        calib::calibrateFromVideo(args.get("video"), static_cast<int>(stride), options, ctx.job);
  }
  if (args.has("json"))
    ctx.out << jsonText(toJson(result), 2) << "\n";
  else
    printText(ctx.out, result);
  return kExitOk;
}

}  // namespace

void registerCalibrateIntrinsicsCommand() {
  registerCommand({"calibrate-intrinsics",
                   "camera intrinsics from chessboard images or video frames, with per-view "
                   "errors and coverage",
                   "calibrate-intrinsics (--images DIR | --video FILE [--stride N]) --board WxH "
                   "--square METRES [--json]\n"
                   "  --board   inner corners of the chessboard, e.g. 9x6\n"
                   "  --square  size of one square in metres\n"
                   "  --stride  video: look at every N-th frame (default 1)",
                   &runCalibrateIntrinsics});
}

}  // namespace s4d::cli
