// `--headless sync SEQ [--auto] [--lidar-peaks T,...] [--video-peaks T,...] [--model NPZ]
// [--json]`: jump peaks per stream and the clock models mapping video and IMU time onto the
// LiDAR clock (t_lidar = (1 + drift) * t_stream + offset, as ground_truth/sync.json).
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/commands/args.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/sync/sequence_sync.h"

namespace s4d::cli {
namespace {

std::vector<double> parseTimes(const std::string& name, const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(v))
      throw UsageError("--" + name + " expects comma-separated seconds, got '" + text + "'");
    out.push_back(v);
  }
  return out;
}

nlohmann::json streamJson(const sync::StreamSync& s, bool fitted) {
  nlohmann::json j;
  j["peaks"] = s.peaks;
  j["peak_scores"] = s.peakScores;
  if (!s.message.empty()) j["message"] = s.message;
  if (!fitted || !s.fit) return j;
  const sync::ClockModel& first = s.fit->clock.segments.front().model;
  j["offset"] = first.offset;
  j["drift"] = first.drift;
  j["residuals"] = s.fit->residuals;
  j["rms"] = s.fit->rms();
  j["notes"] = s.fit->notes;
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& p : s.match.pairs) pairs.push_back({{"stream", p.stream}, {"lidar", p.master}});
  j["pairs"] = pairs;
  nlohmann::json segs = nlohmann::json::array();
  for (const auto& g : s.fit->clock.segments)
    segs.push_back({{"stream_start", std::isfinite(g.streamStart) ? nlohmann::json(g.streamStart)
                                                                  : nlohmann::json(nullptr)},
                    {"offset", g.model.offset},
                    {"drift", g.model.drift}});
  j["segments"] = segs;
  return j;
}

void printStream(std::ostream& out, const sync::StreamSync& s, bool fitted) {
  char buf[160];
  out << s.stream << " peaks:";
  for (std::size_t i = 0; i < s.peaks.size(); ++i) {
    std::snprintf(buf, sizeof buf, " %.4f (score %.2f)", s.peaks[i], s.peakScores[i]);
    out << buf;
  }
  out << "\n";
  if (!s.message.empty()) out << "  " << s.message << "\n";
  if (!fitted) {
    out << "  not fitted: confirm the suggestions with --auto\n";
    return;
  }
  if (!s.fit) return;
  for (const auto& g : s.fit->clock.segments) {
    std::snprintf(buf, sizeof buf, "  from %.3f s: offset %.6f s, drift %.1f ppm\n", g.streamStart,
                  g.model.offset, g.model.drift * 1e6);
    out << buf;
  }
  std::snprintf(buf, sizeof buf, "  %zu matched peaks, rms residual %.2f ms\n",
                s.match.pairs.size(), s.fit->rms() * 1e3);
  out << buf;
  for (const auto& n : s.fit->notes) out << "  note: " << n << "\n";
}

int runSync(CommandContext& ctx) {
  ArgParser args;
  args.flag("auto").flag("json").option("lidar-peaks").option("video-peaks").option("model");
  args.parse(ctx.args, 1, 1);
  sync::SequenceSyncOptions o;
  if (args.has("lidar-peaks")) o.lidarPeaks = parseTimes("lidar-peaks", args.get("lidar-peaks"));
  if (args.has("video-peaks")) o.videoPeaks = parseTimes("video-peaks", args.get("video-peaks"));
  o.modelNpz = args.get("model");
  const bool autoAccept = args.has("auto");
  const sync::SequenceSync s = sync::synchronizeSequence(args.positional()[0], o);
  // Without --auto only the annotator's peaks (and the IMU jumps, found by the public rule)
  // make clock models; suggestions are listed for confirmation.
  const bool lidarOk = autoAccept || !o.lidarPeaks.empty();
  const bool videoFitted = lidarOk && (autoAccept || !o.videoPeaks.empty());
  const bool imuFitted = lidarOk;
  if (args.has("json")) {
    nlohmann::json j;
    j["convention"] = "t_lidar = (1 + drift) * t_stream + offset (LiDAR clock of the PCD names)";
    j["lidar"] = {{"peaks", s.lidarPeaks}, {"peak_scores", s.lidarScores}};
    j["video"] = streamJson(s.video, videoFitted);
    j["imu"] = streamJson(s.imu, imuFitted);
    ctx.out << j.dump(2) << "\n";
  } else {
    char buf[64];
    ctx.out << "lidar peaks:";
    for (std::size_t i = 0; i < s.lidarPeaks.size(); ++i) {
      std::snprintf(buf, sizeof buf, " %.4f (score %.2f)", s.lidarPeaks[i], s.lidarScores[i]);
      ctx.out << buf;
    }
    ctx.out << "\n";
    printStream(ctx.out, s.video, videoFitted);
    printStream(ctx.out, s.imu, imuFitted);
  }
  if ((videoFitted && !s.video.fit) || (imuFitted && !s.imu.fit)) {
    ctx.err << "sync: a stream could not be matched to the LiDAR peaks (see its message)\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

void registerSyncCommand() {
  registerCommand({"sync", "jump peaks per stream and clock models onto the LiDAR clock",
                   "sync SEQ [--auto] [--lidar-peaks T,...] [--video-peaks T,...] [--model NPZ] "
                   "[--json]\n  --auto: accept the suggested LiDAR and video peaks",
                   &runSync});
}

}  // namespace s4d::cli
