// `--headless segment SEQ [--out FILE] [--json] ...`: segments the performer's LiDAR points in
// every frame of a sequence, writes <seq>/<seq>_human_points.json and, when the sequence has a
// ground_truth/human_points.json (generated captures), reports precision and recall.
#include <chrono>
#include <filesystem>
#include <optional>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/base/file_util.h"
#include "core/base/json_text.h"
#include "core/commands/args.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/labels/labels.h"
#include "core/points/human_point_edits.h"
#include "core/points/human_points_metrics.h"
#include "core/points/sequence_human_segmenter.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/sequence/labels_timeline.h"
#include "core/sequence/sequence.h"

namespace s4d::cli {
namespace {

const char* kUsage =
    "segment SEQ [--out FILE] [--json] [--first N] [--last N] [--at X,Y,Z] [--worst N]\n"
    "            [--crop-radius M] [--cluster-tolerance M] [--min-points N]\n"
    "            [--project FILE | --no-edits]\n"
    "  Segments the performer's points in each LiDAR frame of sequence folder SEQ: crop around\n"
    "  the predicted body (previous frame, moved by the IMU motion of <seq>_labels.pkl), ground\n"
    "  removal, Euclidean clustering, validity rules. Writes SEQ/<seq>_human_points.json (or\n"
    "  --out FILE). --at gives the performer's position in the first frame (needed without a\n"
    "  label file). With SEQ/ground_truth/human_points.json prints precision and recall\n"
    "  (micro-averaged over frames; invalid frames count as empty) and the --worst N frames\n"
    "  (default 5). The annotator's per-frame edits (human.points: removed and added points,\n"
    "  invalid marks) in SEQ/<seq>.s4dproj (or --project FILE) are applied on top, unless\n"
    "  --no-edits. Frames are paired by time: a frame whose PCD is missing is a gap, reported\n"
    "  ('gaps' in the JSON) and left out, and every other frame keeps its id.";

Eigen::Vector3d parsePoint(const std::string& text) {
  std::stringstream ss(text);
  Eigen::Vector3d p;
  char c1 = 0, c2 = 0;
  if (!(ss >> p.x() >> c1 >> p.y() >> c2 >> p.z()) || c1 != ',' || c2 != ',' || !p.allFinite())
    throw UsageError("--at expects X,Y,Z, got '" + text + "'");
  return p;
}

nlohmann::json frameScoreJson(const points::HumanPointsFrameScore& s,
                              const points::SequenceSegmentation& result) {
  nlohmann::json j = {{"frame_id", s.frameId},
                      {"precision", s.precision},
                      {"recall", s.recall},
                      {"true_positives", s.truePositives},
                      {"false_positives", s.falsePositives},
                      {"false_negatives", s.falseNegatives}};
  for (const auto& f : result.frames)
    if (f.frameId == s.frameId && !f.segment.reason.empty()) j["reason"] = f.segment.reason;
  return j;
}

// Applies the project's human.points frame items (track 0) to the result; returns how many
// frames were edited. No project file: nothing to apply.
std::size_t applyProjectEdits(const SequenceLayout& layout, const ArgParser& args,
                              points::SequenceSegmentation& result) {
  const std::filesystem::path file = args.has("project")
                                         ? std::filesystem::path(args.get("project"))
                                         : layout.defaultProjectFile();
  std::error_code ec;
  if (!std::filesystem::exists(std::filesystem::symlink_status(file, ec))) {
    if (args.has("project")) throw FormatError(file.string(), "no such project file");
    return 0;
  }
  requireRegularFile(file);  // a folder or FIFO where the project should be is named, not skipped
  ProjectOpenOptions open;
  open.createIfMissing = false;
  ProjectStore store(file, open);
  std::size_t edited = 0;
  for (const FrameItem& item : store.trackItems(annotation_kinds::kHumanPointEdit, 0)) {
    for (auto& f : result.frames) {
      if (f.frameId != item.frame) continue;
      const bool wasValid = f.segment.valid;
      f.segment = points::applyHumanPointEdits(
          f.segment, item.value,
          file.string() + ": human.points frame " + std::to_string(item.frame));
      if (wasValid && !f.segment.valid) --result.validFrames;
      ++edited;
    }
  }
  result.totalIndices = 0;
  for (const auto& f : result.frames) result.totalIndices += f.segment.indices.size();
  return edited;
}

int runSegment(CommandContext& ctx) {
  ArgParser args;
  args.flag("json").option("out").option("first").option("last").option("at").option("worst");
  args.option("crop-radius").option("cluster-tolerance").option("min-points");
  args.option("project").flag("no-edits");
  args.parse(ctx.args, 1, 1);
  points::SequenceSegmentationOptions options;
  options.firstFrame = args.getInt("first", 0);
  options.lastFrame = args.getInt("last", -1);
  options.frame.cropRadius = args.getDouble("crop-radius", options.frame.cropRadius);
  options.frame.clusterTolerance =
      args.getDouble("cluster-tolerance", options.frame.clusterTolerance);
  options.frame.minPoints = int(args.getInt("min-points", options.frame.minPoints));
  if (args.has("at")) options.initialPosition = parsePoint(args.get("at"));
  const long long worstCount = args.getInt("worst", 5);
  if (worstCount < 0) throw UsageError("--worst must be >= 0");
  try {
    options.check();
  } catch (const InvalidArgument& e) {
    throw UsageError(e.what());
  }

  SequenceOpenOptions open;
  open.summarizeStreams = false;  // frames and trajectory only: the segmenter streams the frames
  const auto sequence = Sequence::open(args.positional()[0], open);
  const SequenceLayout& layout = sequence->layout();
  if (layout.lidarFramesDir.empty() || !std::filesystem::is_directory(layout.lidarFramesDir))
    throw FormatError(layout.root.string(), "no LiDAR frame folder (lidar_data/lidar_frames_rot)");
  requireLidarPairing(*sequence);
  const LidarTimeline& timeline = sequence->lidarTimeline();
  std::vector<std::filesystem::path> framePaths;
  for (std::size_t i = 0; i < timeline.size(); ++i)
    framePaths.push_back(sequence->lidarFramePath(i));
  points::SegmentationGuide guide;
  if (!layout.labels.empty()) {
    const labels::Labels labels = labels::readLabels(layout.labels);
    requireLabelsOnTimeline(labels, layout.labels.string(), timeline);
    guide = points::guideFromLabels(labels, timeline.size());
  } else if (!options.initialPosition) {
    throw FormatError(layout.root.string(),
                      "no label file (<seq>_labels.pkl) to predict the performer from, and no "
                      "--at position");
  }

  const auto start = std::chrono::steady_clock::now();
  points::SequenceSegmentation result =
      points::segmentSequence(framePaths, guide, options, ctx.job);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (args.has("project") && args.has("no-edits"))
    throw UsageError("--project and --no-edits exclude each other");
  const std::size_t edited = args.has("no-edits") ? 0 : applyProjectEdits(layout, args, result);
  const std::filesystem::path out = args.has("out") ? std::filesystem::path(args.get("out"))
                                                    : points::humanPointsPath(layout.root);
  points::writeHumanPoints(out, result.asFileFrames());

  std::optional<points::HumanPointsScore> score;
  const auto truthFile = layout.groundTruthDir / "human_points.json";
  if (!layout.groundTruthDir.empty() && std::filesystem::is_regular_file(truthFile))
    score = points::scoreHumanPoints(result.asFileFrames(), points::readHumanPoints(truthFile));
  const auto worst = score ? points::worstFrames(*score, std::size_t(worstCount))
                           : std::vector<points::HumanPointsFrameScore>{};
  const double msPerFrame = result.frames.empty() ? 0 : 1000 * seconds / result.frames.size();

  if (args.has("json")) {
    nlohmann::json j = {{"sequence", layout.name},
                        {"frames", result.frames.size()},
                        {"valid_frames", result.validFrames},
                        {"points", result.totalIndices},
                        {"edited_frames", edited},
                        {"gaps", result.gaps},
                        {"seconds", seconds},
                        {"ms_per_frame", msPerFrame},
                        {"out", out.string()}};
    if (score) {
      nlohmann::json w = nlohmann::json::array();
      for (const auto& s : worst) w.push_back(frameScoreJson(s, result));
      j["truth"] = {{"file", truthFile.string()},
                    {"frames", score->frames},
                    {"precision", score->precision},
                    {"recall", score->recall},
                    {"true_positives", score->truePositives},
                    {"false_positives", score->falsePositives},
                    {"false_negatives", score->falseNegatives},
                    {"worst_frames", w}};
    }
    ctx.out << jsonText(j, 2) << "\n";
    return kExitOk;
  }
  ctx.out << layout.name << ": " << result.frames.size() << " frames, " << result.validFrames
          << " valid, " << result.totalIndices << " human points in " << seconds << " s ("
          << msPerFrame << " ms/frame)";
  if (edited) ctx.out << ", " << edited << " frames edited by the annotator";
  ctx.out << "\n";
  if (!timeline.gaps.empty())
    ctx.out << "capture has " << timeline.gapText() << " (no PCD file; left out)\n";
  if (score) {
    ctx.out << "vs ground truth (" << score->frames << " frames): precision " << score->precision
            << ", recall " << score->recall << " (tp " << score->truePositives << ", fp "
            << score->falsePositives << ", fn " << score->falseNegatives << ")\n";
    for (const auto& s : worst) {
      ctx.out << "  frame " << s.frameId << ": precision " << s.precision << ", recall " << s.recall
              << " (fp " << s.falsePositives << ", fn " << s.falseNegatives << ")";
      const auto& f = result.frames;
      for (const auto& x : f)
        if (x.frameId == s.frameId && !x.segment.reason.empty()) ctx.out << " " << x.segment.reason;
      ctx.out << "\n";
    }
  }
  ctx.out << "wrote " << out.string() << "\n";
  return kExitOk;
}

}  // namespace

void registerSegmentCommand() {
  registerCommand({"segment", "segment the performer's LiDAR points in every frame of a sequence",
                   kUsage, &runSegment});
}

}  // namespace s4d::cli
