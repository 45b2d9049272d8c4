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

void prepareOutDir(const std::filesystem::path& out, bool force) {
  if (std::filesystem::exists(out)) {
    if (!std::filesystem::is_directory(out)) throw FormatError(out.string(), "is not a folder");
    // A killed earlier export may have left its temporaries; they are nobody's work.
    for (const auto& stale : removeStaleTemporaries(out))
      log::info("export: removed the stale temporary ", stale.string());
    if (!force && !std::filesystem::is_empty(out)) {
      throw FormatError(out.string(), "folder is not empty (pass --force to write into it)");
    }
  }
  std::filesystem::create_directories(out);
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
  const FramedMotion ref = readReferenceMotion(layout, spec);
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

ExportResult exportSequence(const std::filesystem::path& sequenceDir,
                            const std::filesystem::path& outDir, const ExportParts& parts,
                            const ExportOptions& options, JobContext& job) {
  prepareOutDir(outDir, options.force);
  ExportInputOptions io;
  io.projectFile = options.projectFile;
  ExportInputs in = loadExportInputs(sequenceDir, io);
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
  job.reportProgress(1.0, "exported");
  return result;
}

}  // namespace s4d
