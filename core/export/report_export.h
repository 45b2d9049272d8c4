#pragma once
// The export report: `<seq>_report.json` (a summary of what the sequence holds and, when a
// reference exists, the evaluation of its current motion in eval_json.h's form with per-frame
// errors) and `<seq>_report.html`, one self-contained page (inline CSS and SVG, no scripts
// or downloads) with the metrics tables and per-frame error plots.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/export/export_inputs.h"
#include "core/export/motion_eval.h"

namespace s4d {

struct ReportInputs {
  const ExportInputs* inputs = nullptr;
  std::optional<MotionEvalResult> evaluation;  // none without a reference
  eval::TrajectoryAlignment alignment = eval::TrajectoryAlignment::None;
  std::string referenceSource;               // where the reference came from
  std::vector<std::filesystem::path> files;  // the other exported files, listed in the page
};

// An SVG line plot of `values` against their index (empty values: a "no data" note).
std::string svgLinePlot(const std::vector<double>& values, const std::string& title,
                        const std::string& unit, int width = 720, int height = 200);

// Writes both files atomically; returns their paths (JSON first).
std::vector<std::filesystem::path> exportReport(const ReportInputs& report,
                                                const std::filesystem::path& dir);

}  // namespace s4d
