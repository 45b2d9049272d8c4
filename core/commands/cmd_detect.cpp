// `--headless detect SEQ|VIDEO [--stride N] [--out FILE] [--format mot|coco] [--force]
// [--scale X] [--threshold X] [--json]`: people detection with OpenCV's built-in HOG
// pedestrian detector, boxes interpolated between keyframes; with a synthetic sequence's
// ground truth also recall and precision at IoU 0.5.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <ostream>
#include <set>

#include <nlohmann/json.hpp>

#include "core/base/json_text.h"
#include "core/commands/args.h"
#include "core/commands/builtin_commands.h"
#include "core/commands/command.h"
#include "core/commands/track_truth.h"
#include "core/detect/detection_scoring.h"
#include "core/detect/hog_person_detector.h"
#include "core/detect/video_detection.h"
#include "core/formats/coco_json.h"
#include "core/formats/mot_text.h"
#include "core/npz/npz.h"
#include "core/pipeline/capture_steps.h"
#include "core/sequence/sequence_layout.h"
#include "core/video/video_reader.h"

namespace s4d::cli {
namespace {

namespace fs = std::filesystem;

const char* kUsage =
    "detect SEQ|VIDEO [--stride N] [--out FILE] [--format mot|coco] [--force] [--scale X]\n"
    "               [--threshold X] [--json]\n"
    "  Detects people in the sequence's video (or in VIDEO) with OpenCV's HOG pedestrian\n"
    "  detector every N frames (default 5), boxes interpolated in between. Writes\n"
    "  <seq>/<seq>_detections_hog_mot.txt (or _coco.json with --format coco; beside VIDEO for\n"
    "  a video) unless --out is given; an existing file is kept unless --force. --scale\n"
    "  resizes frames before detection (default: to about 540 px tall, as the studio does;\n"
    "  0.5 for 1080p, 2 for small videos);\n"
    "  --threshold is the minimum SVM score (default 0.3). Prints counts and frames per\n"
    "  second; with ground_truth/video_truth.npz also recall and precision at IoU 0.5.";

using Truth = std::vector<std::vector<Box2d>>;

// The performer's true boxes per video frame (NaN rows: not visible).
Truth readPerformerBoxes(const fs::path& npzPath) {
  const NpyArray boxes = NpzReader(npzPath).read("boxes");
  boxes.expectShape({-1, 4});
  const std::vector<double> b = boxes.toDoubles();
  Truth truth(boxes.dim(0));
  for (std::size_t f = 0; f < truth.size(); ++f) {
    const double* r = &b[4 * f];
    if (std::isnan(r[0]) || std::isnan(r[1]) || std::isnan(r[2]) || std::isnan(r[3])) continue;
    if (!std::isfinite(r[0]) || !std::isfinite(r[1]) || !std::isfinite(r[2]) ||
        !std::isfinite(r[3]) || r[2] < r[0] || r[3] < r[1])
      throw FormatError(npzPath.string(),
                        "array 'boxes': row " + std::to_string(f) + " is not a box");
    truth[f].push_back({r[0], r[1], r[2], r[3]});
  }
  return truth;
}

// Adds the passers-by the generator drew: their (noisy) simulated detections, labelled in
// ground_truth/tracks.json. Frames where the simulated detector missed them stay without.
bool addPassersBy(const SequenceLayout& layout, Truth& truth) {
  const fs::path tracksJson = layout.groundTruthDir / "tracks.json";
  // Only the generator's own file (our HOG output beside it holds no labels).
  if (layout.detectionsMot.filename().string().find("_tracks_mot") == std::string::npos ||
      !fs::is_regular_file(tracksJson))
    return false;
  const std::vector<Detection> sim = readMot(layout.detectionsMot);
  const std::vector<std::string> labels = readTrackTruth(tracksJson);
  if (labels.size() != sim.size())
    throw FormatError(tracksJson.string(), "has " + std::to_string(labels.size()) +
                                               " entries for " + std::to_string(sim.size()) +
                                               " detections in " + layout.detectionsMot.string());
  for (std::size_t i = 0; i < sim.size(); ++i)
    if (labels[i].rfind("passerby", 0) == 0 && sim[i].frame >= 0 &&
        sim[i].frame < int(truth.size()))
      truth[sim[i].frame].push_back(sim[i].box);
  return true;
}

nlohmann::json scoreJson(const detect::DetectionScore& s) {
  return {{"recall", s.recall()},
          {"precision", s.precision()},
          {"true_positives", s.truePositives},
          {"false_positives", s.falsePositives},
          {"false_negatives", s.falseNegatives}};
}

int runDetect(CommandContext& ctx) {
  ArgParser args;
  args.option("stride").option("out").option("format").option("scale").option("threshold");
  args.flag("json").flag("force");
  args.parse(ctx.args, 1, 1);
  const std::string format = args.get("format", "mot");
  if (format != "mot" && format != "coco")
    throw UsageError("--format expects mot or coco, got '" + format + "'");
  detect::VideoDetectionOptions run;
  run.stride = int(args.getInt("stride", run.stride));
  if (run.stride < 1) throw UsageError("--stride must be at least 1");
  pipeline::DetectRequest request;
  request.run = run;
  // The studio's default: frames resized to about 540 px tall (--scale 0), unless given.
  request.hog.imageScale = args.getDouble("scale", 0.0);
  request.hog.scoreThreshold = args.getDouble("threshold", request.hog.scoreThreshold);
  if (request.hog.imageScale < 0) throw UsageError("--scale must be positive (or 0: automatic)");
  request.coco = format == "coco";
  request.overwrite = args.has("force");
  if (args.has("out")) request.out = args.get("out");

  const fs::path input = args.positional()[0];
  std::optional<SequenceLayout> layout;
  if (fs::is_directory(input)) {
    layout = discoverSequence(input);
    request.sequence = input;
  } else {
    request.video = input;
  }
  // An existing output without --force: OutputExists from the pipeline, a usage error.
  const pipeline::DetectOutcome outcome = pipeline::detectPeopleToFile(request, ctx.job);
  const detect::VideoDetectionResult& result = outcome.result;
  const fs::path& videoPath = outcome.video;
  std::optional<detect::DetectionScore> performer, people;
  if (layout && !layout->groundTruthDir.empty() &&
      fs::is_regular_file(layout->groundTruthDir / "video_truth.npz")) {
    Truth truth = readPerformerBoxes(layout->groundTruthDir / "video_truth.npz");
    performer = detect::scoreDetections(result.detections, truth);
    if (addPassersBy(*layout, truth)) people = detect::scoreDetections(result.detections, truth);
  }

  const int framesWithPeople = [&] {
    std::set<int> seen;
    for (const Detection& d : result.detections) seen.insert(d.frame);
    return int(seen.size());
  }();
  if (args.has("json")) {
    nlohmann::json j = {{"video", videoPath.string()},
                        {"out", outcome.out.string()},
                        {"format", format},
                        {"detector", outcome.detector},
                        {"image_scale", outcome.imageScale},
                        {"stride", run.stride},
                        {"frames", result.framesCovered},
                        {"keyframes", result.keyframes.size()},
                        {"detections", result.detections.size()},
                        {"frames_with_people", framesWithPeople},
                        {"decode_seconds", result.decodeSeconds},
                        {"detect_seconds", result.detectSeconds},
                        {"keyframes_per_second", result.keyframesPerSecond()},
                        {"frames_per_second", result.framesPerSecond()}};
    if (performer) j["truth"]["performer"] = scoreJson(*performer);
    if (people) j["truth"]["people"] = scoreJson(*people);
    ctx.out << jsonText(j, 2) << "\n";
    return kExitOk;
  }
  ctx.out << videoPath.string() << ": " << result.detections.size() << " boxes on "
          << framesWithPeople << " of " << result.framesCovered << " frames (detector on "
          << result.keyframes.size() << " keyframes, stride " << run.stride << "), "
          << result.framesPerSecond() << " frames/s (" << result.keyframesPerSecond()
          << " keyframes/s)\n";
  if (performer)
    ctx.out << "vs the performer's true boxes at IoU 0.5: recall " << performer->recall()
            << ", precision " << performer->precision() << "\n";
  if (people)
    ctx.out << "vs all people (performer + passers-by) at IoU 0.5: recall " << people->recall()
            << ", precision " << people->precision() << "\n";
  ctx.out << "wrote " << outcome.out.string() << "\n";
  return kExitOk;
}

}  // namespace

void registerDetectCommand() {
  registerCommand({"detect", "detect people in a sequence's video (OpenCV HOG), boxes per frame",
                   kUsage, &runDetect});
}

}  // namespace s4d::cli
