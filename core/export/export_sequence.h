#pragma once
// Export of one sequence into a folder (`--headless export`): every file is written under a
// temporary name and renamed when complete, and an existing non-empty folder is refused
// unless `force` is set, so nothing is overwritten silently. Output names are fixed by the
// sequence name (<seq>_labels.pkl, <seq>_tracks.txt, <seq>_sensor.tum, ...), so batch runs
// have deterministic paths.

#include <filesystem>
#include <string>
#include <vector>

#include "core/base/job.h"
#include "core/eval/trajectory_alignment.h"
#include "core/export/overlay_video_export.h"

namespace s4d {

struct ExportParts {
  bool labels = true, tracks = true, trajectories = true, video = true, report = true;
  // "labels,tracks,trajectories,video,report" (any subset, comma separated) or "all".
  // Throws InvalidArgument naming an unknown part.
  static ExportParts parse(const std::string& list);
};

struct ExportOptions {
  bool force = false;                 // write into a non-empty folder (same names replaced)
  std::filesystem::path modelNpz;     // SMPL-layout body model; empty = the procedural body
  std::filesystem::path projectFile;  // empty = <seq>/<seq>.s4dproj when it exists
  // The project report.json names when `projectFile` is a snapshot of it (the studio exports
  // from a copy of the open project); empty = the file read.
  std::filesystem::path projectOrigin;
  // Report reference: "auto" (ground_truth when the sequence has one), "none", or a spec of
  // readReferenceMotion() (ground_truth, FILE.npz, FILE.pkl).
  std::string reference = "auto";
  eval::TrajectoryAlignment alignment = eval::TrajectoryAlignment::None;
  OverlayVideoOptions video;
};

struct ExportResult {
  std::vector<std::filesystem::path> files;  // in writing order
  std::vector<std::string> notes;            // parts skipped and why
};

// The names of the files an export of sequence `name` may write for `parts` (in the folder).
std::vector<std::string> exportFileNames(const std::string& name, const ExportParts& parts);

// Kept in the output folder while an export runs, with the files it may write; removed when
// it finishes. A folder holding it is an interrupted export, which the next export replaces
// (its files and the marker go) without --force.
inline constexpr const char* kExportIncompleteMarker = ".s4d-export-incomplete";

// The inputs are read before the folder is made (bad input leaves none). Throws FormatError
// naming the folder when it exists, is not empty (apart from an interrupted export) and
// !force (or is not a folder), FormatError for bad inputs, Cancelled on cancel.
ExportResult exportSequence(const std::filesystem::path& sequenceDir,
                            const std::filesystem::path& outDir, const ExportParts& parts,
                            const ExportOptions& options, JobContext& job);

}  // namespace s4d
