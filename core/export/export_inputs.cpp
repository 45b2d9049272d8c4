#include "core/export/export_inputs.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/calib/stored_calibration.h"
#include "core/formats/mot_text.h"
#include "core/pipeline/video_overlay.h"
#include "core/project/annotation_kinds.h"
#include "core/sequence/labels_timeline.h"
#include "core/track/project_tracks.h"

namespace s4d {
namespace {

void readCalibration(ExportInputs& in) {
  if (in.labels.rgbInfo) {
    in.camera = in.labels.rgbInfo->camera;
    in.lidarToCamera = in.labels.rgbInfo->lidarToCamera;
  }
  if (in.project) calib::applyStoredCalibration(*in.project, in.camera, in.lidarToCamera);
}

void readTracks(ExportInputs& in) {
  if (in.project) {
    // The track module's reader of track.box / track.performer (the Tracks dock's).
    track::ProjectTracks stored = track::loadProjectTracks(*in.project);
    in.tracks = std::move(stored.boxes);
    in.performerTrack = stored.performer;
    if (!in.tracks.empty()) in.tracksSource = in.project->file().string();
  }
  const auto& mot = in.sequence->layout().detectionsMot;
  if (in.tracks.empty() && !mot.empty()) {
    in.tracks = readMot(mot);
    in.tracksSource = mot.string();
  }
  std::stable_sort(in.tracks.begin(), in.tracks.end(), [](const Detection& a, const Detection& b) {
    return a.frame != b.frame ? a.frame < b.frame : a.trackId < b.trackId;
  });
}

// Index of the time nearest `t` among n times sorted ascending (binary search: the video
// has tens of thousands of frames to place).
template <class TimeAt>
std::size_t nearestSorted(std::size_t n, double t, TimeAt timeAt) {
  std::size_t lo = 0, hi = n;
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (timeAt(mid) < t)
      lo = mid + 1;
    else
      hi = mid;
  }
  if (lo == n) return n - 1;
  if (lo > 0 && std::abs(timeAt(lo - 1) - t) <= std::abs(timeAt(lo) - t)) return lo - 1;
  return lo;
}

}  // namespace

ExportInputs loadExportInputs(const std::filesystem::path& sequenceDir,
                              const ExportInputOptions& options) {
  ExportInputs in;
  SequenceOpenOptions so;
  so.summarizeStreams = false;
  so.summarizeVideo = false;
  in.sequence = Sequence::open(sequenceDir, so);
  const SequenceLayout& layout = in.sequence->layout();
  if (layout.labels.empty()) throw FormatError(sequenceDir.string(), "no <seq>_labels.pkl");
  in.labels = labels::readLabels(layout.labels);
  requireLidarPairing(*in.sequence);  // exported points come from the frames: they must pair
  requireLabelsOnTimeline(in.labels, layout.labels.string(), in.sequence->lidarTimeline());
  const auto projectFile =
      options.projectFile.empty() ? layout.defaultProjectFile() : options.projectFile;
  if (std::filesystem::is_regular_file(projectFile)) {
    ProjectOpenOptions po;
    po.createIfMissing = false;
    in.project = std::make_unique<ProjectStore>(projectFile, po);
    in.projectOrigin = std::filesystem::absolute(projectFile);
  } else if (!options.projectFile.empty()) {
    throw FormatError(projectFile.string(), "no such project file");
  }
  in.motion = pipeline::currentMotion(in.labels, in.project.get());
  in.clocks = pipeline::sequenceStreamClocks(*in.sequence, in.project.get());
  readCalibration(in);
  readTracks(in);
  return in;
}

std::optional<Eigen::Matrix4d> cameraPoseAt(const ExportInputs& in, double lidarTime) {
  const auto& traj = in.labels.firstPerson.lidarTraj;
  Eigen::Vector3d xyz;
  Eigen::Quaterniond q;
  if (!traj.empty()) {
    const auto& row =
        traj[nearestSorted(traj.size(), lidarTime, [&](std::size_t i) { return traj[i][8]; })];
    xyz = Eigen::Vector3d(row[1], row[2], row[3]);
    q = Eigen::Quaterniond(row[7], row[4], row[5], row[6]);
  } else if (!in.sequence->lidarTrajectory().empty()) {
    const auto& t = in.sequence->lidarTrajectory();
    const TimedPose& p =
        t[nearestSorted(t.size(), lidarTime, [&](std::size_t i) { return t[i].time; })];
    xyz = p.translation;
    q = p.rotation;
  } else {
    return std::nullopt;
  }
  Eigen::Matrix4d worldToLidar = Eigen::Matrix4d::Identity();
  const Eigen::Matrix3d r = q.normalized().toRotationMatrix().transpose();
  worldToLidar.topLeftCorner<3, 3>() = r;
  worldToLidar.topRightCorner<3, 1>() = -r * xyz;
  return Eigen::Matrix4d(in.lidarToCamera * worldToLidar);
}

}  // namespace s4d
