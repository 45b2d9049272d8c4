#include "core/export/export_sequence.h"

#include <sstream>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/base/log.h"
#include "core/body/procedural_body.h"
#include "core/export/labels_export.h"
#include "core/export/motion_sources.h"
#include "core/export/report_export.h"
#include "core/export/tracks_export.h"

namespace s4d {
namespace {

namespace fs = std::filesystem;

// The marker an export keeps in its folder until it has finished: its first line says so, the
// others name the files it may write. A rerun finds it and replaces that export's files.
fs::path incompleteMarker(const fs::path& out) {
  return out / kExportIncompleteMarker;
}

void writeMarker(const fs::path& out, const std::string& sequence,
                 const std::vector<std::string>& files) {
  std::string text = "this export of " + sequence +
                     " has not finished (interrupted, or still running); rerunning the export "
                     "replaces it\n";
  for (const auto& f : files) text += f + "\n";
  writeFileAtomic(incompleteMarker(out), text);
}

// Removes what an interrupted export left (its finished files, then the marker); returns how
// many files went.
std::size_t removeInterruptedExport(const fs::path& out) {
  const std::string text = readFileText(incompleteMarker(out));
  std::size_t removed = 0, line = 0;
  std::error_code ec;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const std::string name = text.substr(at, end - at);
    at = end + 1;
    if (line++ == 0 || name.empty() || name.find('/') != std::string::npos || name == "..")
      continue;  // the header, and nothing outside the folder
    if (fs::is_regular_file(out / name, ec)) removed += fs::remove(out / name, ec);
  }
  fs::remove(incompleteMarker(out));
  return removed;
}

void prepareOutDir(const fs::path& out, bool force) {
  if (fs::exists(out)) {
    if (!fs::is_directory(out)) throw FormatError(out.string(), "is not a folder");
    // A killed earlier export may have left its temporaries; they are nobody's work.
    for (const auto& stale : removeStaleTemporaries(out))
      log::info("export: removed the stale temporary ", stale.string());
    if (fs::is_regular_file(incompleteMarker(out)))
      log::info("export: ", out.string(), " held an interrupted export; replaced its ",
                removeInterruptedExport(out), " files");
    if (!force && !fs::is_empty(out)) {
      throw FormatError(out.string(), "folder is not empty (pass --force to write into it)");
    }
  }
  fs::create_directories(out);
}

std::optional<MotionEvalResult> evaluateForReport(const ExportInputs& in, const BodyModel& model,
                                                  const ExportOptions& o, std::string& source,
                                                  JobContext& job) {
  const auto& layout = in.sequence->layout();
  std::string spec = o.reference;
  if (spec == "auto") {
    spec = std::filesystem::is_regular_file(layout.root / "ground_truth" / "smpl_gt.npz")
               ? "ground_truth"
               : "none";
  }
  if (spec == "none") return std::nullopt;
  const FramedMotion ref = readReferenceMotion(layout, spec, &in.sequence->lidarTimeline());
  source = ref.source;
  FramedMotion est{in.motion.motion, in.labels.frameNum, "current motion"};
  MotionEvalOptions eo;
  eo.alignment = o.alignment;
  return evaluateMotion(model, est, ref, eo, &job);
}

}  // namespace

ExportParts ExportParts::parse(const std::string& list) {
  if (list.empty() || list == "all") return {};
  ExportParts p{false, false, false, false, false};
  std::stringstream ss(list);
  std::string part;
  while (std::getline(ss, part, ',')) {
    if (part == "labels")
      p.labels = true;
    else if (part == "tracks")
      p.tracks = true;
    else if (part == "trajectories")
      p.trajectories = true;
    else if (part == "video")
      p.video = true;
    else if (part == "report")
      p.report = true;
    else
      throw InvalidArgument("unknown export part '" + part +
                            "' (labels, tracks, trajectories, video, report)");
  }
  return p;
}

std::vector<std::string> exportFileNames(const std::string& name, const ExportParts& parts) {
  std::vector<std::string> files;
  const auto add = [&](bool part, std::initializer_list<const char*> suffixes) {
    if (part)
      for (const char* s : suffixes) files.push_back(name + s);
  };
  add(parts.labels, {"_labels.pkl"});
  add(parts.tracks, {"_tracks.txt"});
  add(parts.trajectories, {"_sensor.tum", "_performer.tum", "_scanner_body.tum"});
  add(parts.video, {"_overlay.mp4"});
  add(parts.report, {"_report.json", "_report.html"});
  return files;
}

ExportResult exportSequence(const std::filesystem::path& sequenceDir,
                            const std::filesystem::path& outDir, const ExportParts& parts,
                            const ExportOptions& options, JobContext& job) {
  ExportInputOptions io;
  io.projectFile = options.projectFile;
  ExportInputs in = loadExportInputs(sequenceDir, io);  // bad input: no folder is made
  prepareOutDir(outDir, options.force);
  writeMarker(outDir, in.sequence->name(), exportFileNames(in.sequence->name(), parts));
  if (in.project && !options.projectOrigin.empty()) in.projectOrigin = options.projectOrigin;
  const BodyModel model =
      options.modelNpz.empty() ? makeProceduralBodyModel() : BodyModel::load(options.modelNpz);
  const std::string name = in.sequence->name();
  ExportResult result;

  if (parts.labels) {
    SubJobContext sub(job, 0.0, 0.15);
    result.files.push_back(outDir / (name + "_labels.pkl"));
    exportLabels(in, result.files.back(), sub);
  }
  if (parts.tracks) {
    const auto path = outDir / (name + "_tracks.txt");
    if (exportTracks(in, path))
      result.files.push_back(path);
    else
      result.notes.push_back("tracks: the sequence has no tracked boxes");
  }
  if (parts.trajectories) {
    SubJobContext sub(job, 0.15, 0.25);
    for (auto& f : exportTrajectories(in, model, outDir, sub)) result.files.push_back(f);
  }
  if (parts.video) {
    SubJobContext sub(job, 0.25, 0.9);
    if (in.sequence->layout().video.empty()) {
      result.notes.push_back("video: the sequence has no video");
    } else {
      result.files.push_back(outDir / (name + "_overlay.mp4"));
      exportOverlayVideo(in, model, result.files.back(), options.video, sub);
    }
  }
  if (parts.report) {
    SubJobContext sub(job, 0.9, 1.0);
    ReportInputs r;
    r.inputs = &in;
    r.alignment = options.alignment;
    r.evaluation = evaluateForReport(in, model, options, r.referenceSource, sub);
    r.files = result.files;
    for (auto& f : exportReport(r, outDir)) result.files.push_back(f);
  }
  fs::remove(incompleteMarker(outDir));  // finished: the folder is a whole export
  job.reportProgress(1.0, "exported");
  return result;
}

}  // namespace s4d
