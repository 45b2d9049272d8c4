// `--headless track SEQ [--json] [--out FILE] [--source coco|mot] [tracker options]`: runs the
// 2D tracker on a sequence's detections and prints a summary; writes MOT text only with --out.
#include <chrono>
#include <ostream>

#include <nlohmann/json.hpp>

#include "core/base/json_text.h"
#include "core/commands/args.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/commands/track_truth.h"
#include "core/formats/coco_json.h"
#include "core/formats/mot_text.h"
#include "core/pipeline/sequence_detections.h"
#include "core/sequence/sequence_layout.h"
#include "core/track/join_hints.h"
#include "core/track/track_review.h"
#include "core/track/tracker.h"

namespace s4d::cli {
namespace {

const char* kUsage =
    "track SEQ [--json] [--out FILE] [--source coco|mot] [--min-hits N] [--max-misses N]\n"
    "          [--min-similarity X] [--keypoint-weight X] [--fps X]\n"
    "  Tracks the detections of sequence folder SEQ (<seq>_detections_coco.json, with\n"
    "  keypoints, by default; else <seq>_tracks_mot.txt, whose IDs are ignored). COCO image ids\n"
    "  are taken as 0-based frames. Prints tracks, join hints and review items; with\n"
    "  ground_truth/tracks.json also MOTA/IDF1 against the true identities. --out writes the\n"
    "  tracks as MOTChallenge text (untracked boxes left out). --fps is for the jump check.";

nlohmann::json metricsJson(const eval::MotMetrics& m) {
  return {{"mota", m.mota},
          {"motp", m.motp},
          {"idf1", m.idf1},
          {"id_switches", m.switches},
          {"fragmentations", m.fragmentations},
          {"false_positives", m.falsePositives},
          {"misses", m.misses},
          {"matches", m.matches}};
}

int runTrack(CommandContext& ctx) {
  ArgParser args;
  args.flag("json").option("out").option("source").option("min-hits").option("max-misses");
  args.option("min-similarity").option("keypoint-weight").option("fps");
  args.parse(ctx.args, 1, 1);
  const std::string source = args.get("source");
  if (!source.empty() && source != "coco" && source != "mot") {
    throw UsageError("--source expects coco or mot, got '" + source + "'");
  }
  track::TrackerOptions options;
  options.minHits = int(args.getInt("min-hits", options.minHits));
  options.maxMisses = int(args.getInt("max-misses", options.maxMisses));
  options.minSimilarity = args.getDouble("min-similarity", options.minSimilarity);
  options.keypointWeight = args.getDouble("keypoint-weight", options.keypointWeight);
  track::TrackReviewOptions review;
  review.fps = args.getDouble("fps", review.fps);
  try {
    options.check();
    review.check();
  } catch (const UsageError&) {
    throw;
  } catch (const InvalidArgument& e) {
    throw UsageError(e.what());
  }

  const SequenceLayout layout = discoverSequence(args.positional()[0]);
  const pipeline::SequenceDetections read =
      pipeline::readSequenceDetections(layout, source == "coco"  ? pipeline::DetectionSource::Coco
                                               : source == "mot" ? pipeline::DetectionSource::Mot
                                                                 : pipeline::DetectionSource::Any);
  const std::string& used = read.file;
  const std::vector<Detection>& dets = read.detections;
  const auto start = std::chrono::steady_clock::now();
  track::TrackerResult result = track::trackDetections(dets, options, &ctx.job);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto hints = track::suggestJoins(result.detections);
  const auto items = track::reviewTracks(result.detections, review);

  std::optional<TrackTruthReport> truth;
  const auto truthFile = layout.groundTruthDir / "tracks.json";
  if (!layout.groundTruthDir.empty() && std::filesystem::is_regular_file(truthFile)) {
    truth = scoreAgainstTruth(result.detections, readTrackTruth(truthFile), truthFile.string());
  }
  if (args.has("out")) {
    std::vector<Detection> tracked;
    for (const Detection& d : result.detections) {
      if (d.trackId >= 0) tracked.push_back(d);
    }
    writeMot(args.get("out"), tracked);
  }

  if (args.has("json")) {
    nlohmann::json j = {{"detections_file", used},
                        {"detections", dets.size()},
                        {"tracks", result.trackCount},
                        {"tracked", result.trackedCount},
                        {"untracked", result.untrackedCount},
                        {"seconds", seconds},
                        {"join_hints", hints.size()},
                        {"review_items", items.size()}};
    nlohmann::json top = nlohmann::json::array();
    for (std::size_t i = 0; i < hints.size() && i < 10; ++i) {
      top.push_back({{"ending", hints[i].endingId},
                     {"starting", hints[i].startingId},
                     {"gap", hints[i].gap},
                     {"score", hints[i].score}});
    }
    j["top_join_hints"] = top;
    if (truth) {
      j["truth"] = {{"all", metricsJson(truth->all)},
                    {"performer", metricsJson(truth->performer)},
                    {"performer_tracks", truth->performerTracks},
                    {"joins_accepted", truth->joinsAccepted},
                    {"wrong_hints_skipped", truth->wrongHintsSkipped},
                    {"performer_switches_left", truth->performerSwitchesLeft}};
    }
    if (args.has("out")) j["out"] = args.get("out");
    ctx.out << jsonText(j, 2) << "\n";
    return kExitOk;
  }
  ctx.out << used << ": " << dets.size() << " detections -> " << result.trackCount << " tracks ("
          << result.trackedCount << " tracked, " << result.untrackedCount << " untracked) in "
          << seconds << " s\n";
  ctx.out << hints.size() << " join hints";
  for (std::size_t i = 0; i < hints.size() && i < 5; ++i) {
    ctx.out << (i ? ", " : ": ") << hints[i].endingId << "->" << hints[i].startingId << " ("
            << hints[i].score << ")";
  }
  ctx.out << "\n" << items.size() << " review items\n";
  for (std::size_t i = 0; i < items.size() && i < 5; ++i)
    ctx.out << "  " << items[i].message << "\n";
  if (truth) {
    const auto& a = truth->all;
    const auto& p = truth->performer;
    ctx.out << "vs ground truth: MOTA " << a.mota << ", IDF1 " << a.idf1 << ", ID switches "
            << a.switches << "; performer: " << truth->performerTracks << " tracks, " << p.switches
            << " ID switches, " << truth->joinsAccepted << " joins accepted for "
            << truth->performerSwitchesLeft << " left (" << truth->wrongHintsSkipped
            << " wrong hints skipped)\n";
  }
  if (args.has("out")) ctx.out << "wrote " << args.get("out") << "\n";
  return kExitOk;
}

}  // namespace

void registerTrackCommand() {
  registerCommand({"track", "track the 2D person detections of a sequence, with join hints", kUsage,
                   &runTrack});
}

}  // namespace s4d::cli
