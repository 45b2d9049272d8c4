#include "core/export/labels_export.h"

#include <algorithm>
#include <set>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/base/file_util.h"
#include "core/project/annotation_kinds.h"

namespace s4d {
namespace {

// Per LiDAR frame id: the performer's point indices from the segmenter's file.
std::vector<std::pair<std::int64_t, std::vector<std::int64_t>>> readSegmentation(
    const std::filesystem::path& path) {
  const std::string file = path.string();
  const auto j = nlohmann::json::parse(readFileText(path), nullptr, false);
  if (j.is_discarded() || !j.is_array()) throw FormatError(file, "expected a JSON array");
  std::vector<std::pair<std::int64_t, std::vector<std::int64_t>>> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const auto& e = j[i];
    const std::string where = "entry " + std::to_string(i);
    if (!e.is_object() || !e.contains("frame_id") || !e["frame_id"].is_number_integer() ||
        !e.contains("indices") || !e["indices"].is_array()) {
      throw FormatError(file, where + ": expected {\"frame_id\": int, \"indices\": [...]}");
    }
    std::vector<std::int64_t> idx;
    idx.reserve(e["indices"].size());
    for (const auto& v : e["indices"]) {
      if (!v.is_number_integer()) throw FormatError(file, where + ": indices must be integers");
      idx.push_back(v.get<std::int64_t>());
    }
    out.emplace_back(e["frame_id"].get<std::int64_t>(), std::move(idx));
  }
  return out;
}

struct PointEdit {
  std::set<std::int64_t> removed;
  std::vector<Eigen::Vector3f> added;
  bool invalid = false;
};

PointEdit readPointEdit(ProjectStore* project, std::int64_t frame) {
  PointEdit e;
  if (!project) return e;
  const auto text = project->getFrameItem(annotation_kinds::kHumanPointEdit, 0, frame);
  if (!text) return e;
  const std::string file = project->file().string();
  const auto j = nlohmann::json::parse(*text, nullptr, false);
  if (!j.is_object()) {
    throw FormatError(file, "human.points frame " + std::to_string(frame) + ": not an object");
  }
  try {
    for (const auto& r : j.value("removed", nlohmann::json::array()))
      e.removed.insert(r.get<std::int64_t>());
    for (const auto& a : j.value("added", nlohmann::json::array()))
      e.added.emplace_back(a.at(0).get<float>(), a.at(1).get<float>(), a.at(2).get<float>());
    e.invalid = j.value("invalid", false);
  } catch (const nlohmann::json::exception& x) {
    throw FormatError(file, "human.points frame " + std::to_string(frame) + ": " + x.what());
  }
  return e;
}

void segmentedPoints(const ExportInputs& in, const std::filesystem::path& path,
                     labels::SecondPerson& sp, JobContext& job) {
  const auto frames = readSegmentation(path);
  const std::string file = path.string();
  sp.pointClouds.clear();
  sp.pointFrame.clear();
  const std::set<std::int64_t> labelled(in.labels.frameNum.begin(), in.labels.frameNum.end());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    job.throwIfCancelled();
    job.reportProgress(double(i) / frames.size(), "human points");
    const auto& [frameId, indices] = frames[i];
    if (!labelled.count(frameId)) continue;  // point_frame must be a subset of frame_num
    if (frameId < 0 || std::size_t(frameId) >= in.sequence->lidarFrameCount()) {
      throw FormatError(file, "frame_id " + std::to_string(frameId) + " is not a LiDAR frame");
    }
    const PointEdit edit = readPointEdit(in.project.get(), frameId);
    if (edit.invalid) continue;
    const auto cloud = in.sequence->lidarFrame(std::size_t(frameId));
    std::vector<Eigen::Vector3f> pts;
    pts.reserve(indices.size() + edit.added.size());
    for (const std::int64_t k : indices) {
      if (k < 0 || std::size_t(k) >= cloud->size()) {
        throw FormatError(file, "frame_id " + std::to_string(frameId) + ": point index " +
                                    std::to_string(k) + " outside its " +
                                    std::to_string(cloud->size()) + " points");
      }
      if (!edit.removed.count(k)) pts.push_back(cloud->xyz[std::size_t(k)]);
    }
    pts.insert(pts.end(), edit.added.begin(), edit.added.end());
    sp.pointFrame.push_back(frameId);
    sp.pointClouds.push_back(std::move(pts));
  }
}

}  // namespace

labels::Labels buildExportLabels(const ExportInputs& in, JobContext& job) {
  labels::Labels out = in.labels;
  auto& sp = out.secondPerson;
  sp.optPose = in.motion.motion.poses;
  sp.optTrans = in.motion.motion.trans;

  if (out.rgbInfo && in.camera) {
    const double fps = out.rgbInfo->camera.fps;
    out.rgbInfo->camera = *in.camera;
    if (in.camera->fps <= 0) out.rgbInfo->camera.fps = fps;
    out.rgbInfo->lidarToCamera = in.lidarToCamera;
  }
  if (out.rgbFrames) {
    auto& rf = *out.rgbFrames;
    for (std::size_t j = 0; j < rf.lidarTstamps.size() && j < rf.camPose.size(); ++j) {
      if (auto pose = cameraPoseAt(in, rf.lidarTstamps[j])) rf.camPose[j] = *pose;
    }
    if (in.performerTrack) {  // the performer's track replaces the file's boxes and skeletons
      std::fill(rf.bbox.begin(), rf.bbox.end(), std::nullopt);
      std::fill(rf.skel2d.begin(), rf.skel2d.end(), std::nullopt);
      for (const Detection& d : in.tracks) {
        if (d.trackId != *in.performerTrack || d.frame < 0) continue;
        const auto f = std::size_t(d.frame);
        if (f < rf.bbox.size()) rf.bbox[f] = d.box;
        if (d.hasKeypoints && f < rf.skel2d.size()) rf.skel2d[f] = d.keypoints;
      }
    }
  }
  const auto& layout = in.sequence->layout();
  const auto segmentation = layout.root / (layout.name + "_human_points.json");
  if (std::filesystem::is_regular_file(segmentation)) segmentedPoints(in, segmentation, sp, job);
  return out;
}

void exportLabels(const ExportInputs& in, const std::filesystem::path& path, JobContext& job) {
  labels::writeLabels(path, buildExportLabels(in, job));
}

}  // namespace s4d
