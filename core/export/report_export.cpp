#include "core/export/report_export.h"
#include "core/base/json_text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/base/file_util.h"
#include "core/export/eval_json.h"

namespace s4d {
namespace {

std::string escapeHtml(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string fixed(double v, int decimals = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string statisticsRow(const std::string& name, const eval::ErrorStatistics& s,
                          const std::string& unit) {
  std::string row = "<tr><th>" + escapeHtml(name) + " (" + unit + ")</th>";
  for (const double v : {s.rmse, s.mean, s.median, s.std, s.min, s.max})
    row += "<td>" + fixed(v) + "</td>";
  return row + "</tr>\n";
}

nlohmann::json summaryJson(const ReportInputs& r) {
  const ExportInputs& in = *r.inputs;
  nlohmann::json j;
  j["sequence"] = in.sequence->name();
  j["label_frames"] = in.labels.frameNum.size();
  j["lidar_frames"] = in.sequence->lidarFrameCount();
  j["video_frames"] = in.labels.totalFrames;
  j["accepted_segments"] = in.motion.acceptedSegments;
  j["fitted_frames"] = in.motion.fittedFrames();
  j["tracks_source"] = in.tracksSource;
  j["tracked_boxes"] = in.tracks.size();
  j["project"] = in.project ? in.projectOrigin.string() : std::string();
  if (in.performerTrack) j["performer_track"] = *in.performerTrack;
  j["files"] = nlohmann::json::array();
  for (const auto& f : r.files) j["files"].push_back(f.filename().string());
  if (r.evaluation) {
    j["reference"] = r.referenceSource;
    j["evaluation"] = motionEvalToJson(*r.evaluation, r.alignment, true);
  }
  return j;
}

std::string htmlPage(const ReportInputs& r, const nlohmann::json& summary) {
  const ExportInputs& in = *r.inputs;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>"
    << escapeHtml(in.sequence->name()) << " report</title>\n<style>body{font-family:sans-serif;"
    << "margin:2em;color:#222}table{border-collapse:collapse;margin:1em 0}td,th{border:1px "
       "solid #bbb;padding:4px 8px;text-align:right}th{background:#eee}svg{display:block;"
       "margin:1em 0}</style></head><body>\n";
  h << "<h1>" << escapeHtml(in.sequence->name()) << "</h1>\n<table>\n";
  for (const char* key : {"label_frames", "lidar_frames", "video_frames", "accepted_segments",
                          "fitted_frames", "tracked_boxes"}) {
    h << "<tr><th>" << key << "</th><td>" << summary[key].dump() << "</td></tr>\n";
  }
  h << "</table>\n";
  if (r.evaluation) {
    const MotionEvalResult& e = *r.evaluation;
    h << "<h2>Current motion against " << escapeHtml(r.referenceSource) << "</h2>\n"
      << "<p>" << e.frameIds.size() << " frames, alignment "
      << eval::trajectoryAlignmentName(r.alignment) << ", scale " << fixed(e.alignment.scale, 4)
      << "</p>\n<table><tr><th></th><th>rmse</th><th>mean</th><th>median</th><th>std</th>"
      << "<th>min</th><th>max</th></tr>\n"
      << statisticsRow("MPJPE", e.mpjpe, "mm") << statisticsRow("PA-MPJPE", e.paMpjpe, "mm")
      << statisticsRow("G-MPJPE", e.globalMpjpe, "mm")
      << statisticsRow("ATE", e.ate.statistics, "m") << statisticsRow("RPE", e.rpe.statistics, "m")
      << "</table>\n";
    h << svgLinePlot(e.body.mpjpe, "MPJPE per frame", "mm")
      << svgLinePlot(e.body.globalMpjpe, "G-MPJPE per frame", "mm")
      << svgLinePlot(e.ate.errors, "ATE per frame", "m");
  } else {
    h << "<p>No reference motion: no metrics.</p>\n";
  }
  h << "<h2>Files</h2><ul>\n";
  for (const auto& f : r.files) h << "<li>" << escapeHtml(f.filename().string()) << "</li>\n";
  h << "</ul></body></html>\n";
  return h.str();
}

}  // namespace

std::string svgLinePlot(const std::vector<double>& values, const std::string& title,
                        const std::string& unit, int width, int height) {
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" viewBox=\"0 0 " << width << " " << height << "\">\n<text x=\"8\" y=\"16\" "
    << "font-size=\"13\">" << escapeHtml(title) << " (" << escapeHtml(unit) << ")</text>\n";
  const double left = 56, right = width - 8.0, top = 26, bottom = height - 20.0;
  s << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << right - left << "\" height=\""
    << bottom - top << "\" fill=\"none\" stroke=\"#999\"/>\n";
  if (values.empty()) return s.str() + "<text x=\"64\" y=\"60\">no data</text></svg>\n";
  const double maxV = std::max(1e-12, *std::max_element(values.begin(), values.end()));
  const double minV = std::min(0.0, *std::min_element(values.begin(), values.end()));
  const double n = std::max<double>(1, values.size() - 1);
  s << "<polyline fill=\"none\" stroke=\"#c33\" stroke-width=\"1.2\" points=\"";
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double x = left + (right - left) * double(i) / n;
    const double y = bottom - (bottom - top) * (values[i] - minV) / (maxV - minV);
    s << fixed(x, 1) << "," << fixed(y, 1) << (i + 1 < values.size() ? " " : "");
  }
  s << "\"/>\n<text x=\"4\" y=\"" << top + 10 << "\" font-size=\"11\">" << fixed(maxV, 3)
    << "</text>\n<text x=\"4\" y=\"" << bottom << "\" font-size=\"11\">" << fixed(minV, 3)
    << "</text>\n<text x=\"" << left << "\" y=\"" << height - 4 << "\" font-size=\"11\">frame 0"
    << "</text>\n<text x=\"" << right - 60 << "\" y=\"" << height - 4 << "\" font-size=\"11\">"
    << values.size() - 1 << "</text>\n</svg>\n";
  return s.str();
}

std::vector<std::filesystem::path> exportReport(const ReportInputs& report,
                                                const std::filesystem::path& dir) {
  const std::string name = report.inputs->sequence->name();
  const nlohmann::json summary = summaryJson(report);
  const auto json = dir / (name + "_report.json"), html = dir / (name + "_report.html");
  writeFileAtomic(json, jsonText(summary, 2) + "\n");
  writeFileAtomic(html, htmlPage(report, summary));
  return {json, html};
}

}  // namespace s4d
