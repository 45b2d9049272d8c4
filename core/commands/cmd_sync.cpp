// `--headless sync SEQ [--auto] [--lidar-peaks T,...] [--video-peaks T,...] [--model NPZ]
// [--project FILE | --apply] [--json]`: jump peaks per stream and the clock models mapping
// video and IMU time onto the LiDAR clock (t_lidar = (1 + drift) * t_stream + offset, as
// ground_truth/sync.json). With a project, the manual peaks stored there are used, and the
// peaks and clocks of the run are stored as one undo step.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/base/json_text.h"
#include "core/commands/args.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "core/sequence/sequence_layout.h"
#include "core/sync/sequence_sync.h"
#include "core/sync/sync_session.h"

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

// The annotator's peaks of a stream from the project when any of them is manual.
void takeManualPeaks(const sync::SyncSession& session, sync::PeakStream stream,
                     std::vector<double>& given) {
  if (!given.empty() || !session.hasManualPeaks(stream)) return;
  for (const sync::SyncPeak& p : session.peaksOf(stream)) given.push_back(p.time);
}

struct Stored {
  std::size_t peaks = 0;
  bool clocks = false;
};

// The run's peaks (given ones as manual, detected ones as auto, each replacing what its
// stream held of that source) and its clocks, as one undo step.
Stored storeRun(sync::SyncSession& session, const sync::SequenceSync& s,
                const sync::SequenceSyncOptions& used, const sync::SequenceSyncOptions& cli,
                bool videoFitted, bool imuFitted) {
  using sync::PeakStream;
  Stored stored;
  session.beginMacro("Headless sync");
  std::vector<sync::SyncPeak> detected;
  std::vector<PeakStream> detectedStreams;
  auto take = [&](PeakStream stream, const std::vector<double>& cliPeaks,
                  const std::vector<double>& usedPeaks, bool accepted) {
    if (!cliPeaks.empty()) {
      for (const sync::SyncPeak& p : session.peaksOf(stream)) session.deletePeak(p.key);
      for (const double t : cliPeaks) session.addPeak(stream, t, "manual");
      stored.peaks += cliPeaks.size();
    } else if (usedPeaks.empty() && accepted) {
      detectedStreams.push_back(stream);
    }
  };
  take(PeakStream::Lidar, cli.lidarPeaks, used.lidarPeaks, videoFitted || imuFitted);
  take(PeakStream::Rgb, cli.videoPeaks, used.videoPeaks, videoFitted);
  take(PeakStream::Mocap, cli.imuPeaks, used.imuPeaks, imuFitted);
  for (const sync::SyncPeak& p : sync::SyncSession::suggestionsOf(s))
    if (std::find(detectedStreams.begin(), detectedStreams.end(), p.stream) !=
        detectedStreams.end())
      detected.push_back(p);
  session.setSuggestions(std::move(detected));
  if (!detectedStreams.empty()) stored.peaks += session.acceptSuggestions(detectedStreams);
  sync::SessionFit fit;
  if (videoFitted) fit.rgb.fit = s.video.fit;
  if (imuFitted) fit.mocap.fit = s.imu.fit;
  if (fit.rgb.fit || fit.mocap.fit) {
    session.storeClocks(fit);
    stored.clocks = true;
  }
  session.endMacro();
  return stored;
}

int runSync(CommandContext& ctx) {
  ArgParser args;
  args.flag("auto").flag("json").flag("apply");
  args.option("lidar-peaks").option("video-peaks").option("model").option("project");
  args.parse(ctx.args, 1, 1);
  const std::filesystem::path sequence = args.positional()[0];
  sync::SequenceSyncOptions cli;
  if (args.has("lidar-peaks")) cli.lidarPeaks = parseTimes("lidar-peaks", args.get("lidar-peaks"));
  if (args.has("video-peaks")) cli.videoPeaks = parseTimes("video-peaks", args.get("video-peaks"));
  cli.modelNpz = args.get("model");
  if (args.has("project") && args.has("apply"))
    throw UsageError(
        "--project and --apply are exclusive (--apply uses the sequence's own project)");
  std::unique_ptr<ProjectStore> store;
  std::unique_ptr<UndoStack> undo;
  std::unique_ptr<sync::SyncSession> session;
  if (args.has("project") || args.has("apply")) {
    store = std::make_unique<ProjectStore>(args.has("project")
                                               ? std::filesystem::path(args.get("project"))
                                               : discoverSequence(sequence).defaultProjectFile());
    undo = std::make_unique<UndoStack>(*store);
    session = std::make_unique<sync::SyncSession>(
        *store, [&undo](std::unique_ptr<Command> c) { undo->push(std::move(c)); });
  }
  sync::SequenceSyncOptions o = cli;
  if (session) {
    takeManualPeaks(*session, sync::PeakStream::Lidar, o.lidarPeaks);
    takeManualPeaks(*session, sync::PeakStream::Rgb, o.videoPeaks);
    takeManualPeaks(*session, sync::PeakStream::Mocap, o.imuPeaks);
  }
  const bool autoAccept = args.has("auto");
  const sync::SequenceSync s = sync::synchronizeSequence(sequence, o);
  // Without --auto only the annotator's peaks (and the IMU jumps, found by the public rule)
  // make clock models; suggestions are listed for confirmation.
  const bool lidarOk = autoAccept || !o.lidarPeaks.empty();
  const bool videoFitted = lidarOk && (autoAccept || !o.videoPeaks.empty());
  const bool imuFitted = lidarOk;
  Stored stored;
  if (session) stored = storeRun(*session, s, o, cli, videoFitted, imuFitted);
  if (args.has("json")) {
    nlohmann::json j;
    j["convention"] = "t_lidar = (1 + drift) * t_stream + offset (LiDAR clock of the PCD names)";
    j["lidar"] = {{"peaks", s.lidarPeaks}, {"peak_scores", s.lidarScores}};
    j["video"] = streamJson(s.video, videoFitted);
    j["imu"] = streamJson(s.imu, imuFitted);
    if (store)
      j["project"] = {{"file", store->file().string()},
                      {"stored_peaks", stored.peaks},
                      {"stored_clocks", stored.clocks}};
    ctx.out << jsonText(j, 2) << "\n";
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
    if (store)
      ctx.out << "project " << store->file().string() << ": stored " << stored.peaks << " peaks"
              << (stored.clocks ? " and the clock models" : "") << " (one undo step)\n";
  }
  if ((videoFitted && !s.video.fit) || (imuFitted && !s.imu.fit)) {
    ctx.err << "sync: a stream could not be matched to the LiDAR peaks (see its message)\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

void registerSyncCommand() {
  registerCommand(
      {"sync", "jump peaks per stream and clock models onto the LiDAR clock",
       "sync SEQ [--auto] [--lidar-peaks T,...] [--video-peaks T,...] [--model NPZ] "
       "[--project FILE | --apply] [--json]\n  --auto: accept the suggested LiDAR and video peaks\n"
       "  --project FILE: use the manual peaks stored there; store the peaks and clocks "
       "(one undo step)\n  --apply: the same with the sequence's own project (as the studio opens)",
       &runSync});
}

}  // namespace s4d::cli
