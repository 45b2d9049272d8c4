#include "core/pipeline/scene_layer_data.h"

#include <algorithm>
#include <cstdlib>
#include <unordered_map>

#include <Eigen/Geometry>

#include "core/base/error.h"
#include "core/base/log.h"
#include "core/body/procedural_body.h"
#include "core/labels/labels.h"
#include "core/mapping/scene_mesh.h"
#include "core/npz/npz.h"
#include "core/pipeline/ground_truth.h"
#include "core/pipeline/npz_imu_motion.h"
#include "core/pointcloud/scene_lod.h"
#include "core/project/project_paths.h"
#include "core/sequence/labels_timeline.h"
#include "core/sequence/sequence.h"

namespace s4d::pipeline {
namespace {

std::shared_ptr<const BodyModel> loadBodyModel(const SceneLayerDataOptions& options) {
  std::filesystem::path path = options.bodyModel;
  if (path.empty())
    if (const char* env = std::getenv("S4D_SMPL_MODEL")) path = env;
  if (!path.empty()) return std::make_shared<const BodyModel>(BodyModel::load(path));
  return std::make_shared<const BodyModel>(makeProceduralBodyModel());
}

// The frame id of each LiDAR frame: from the trajectory when it covers every frame.
std::vector<std::int64_t> lidarFrameIds(const Sequence& seq) {
  const auto& traj = seq.lidarTrajectory();
  std::vector<std::int64_t> ids(seq.lidarFrameCount());
  const bool fromTraj = traj.size() == ids.size();
  for (std::size_t i = 0; i < ids.size(); ++i)
    ids[i] = fromTraj && traj[i].frameId >= 0 ? traj[i].frameId : static_cast<std::int64_t>(i);
  return ids;
}

void readLabelParts(const Sequence& seq, const BodyModel& model, SceneLayerData& out) {
  const labels::Labels lab = labels::readLabels(seq.layout().labels);
  requireLabelsOnTimeline(lab, seq.layout().labels.string(), seq.lidarTimeline());
  const std::vector<std::int64_t> ids = lidarFrameIds(seq);
  std::unordered_map<std::int64_t, int> rowOfId;
  for (std::size_t r = 0; r < lab.frameNum.size(); ++r)
    rowOfId[lab.frameNum[r]] = static_cast<int>(r);
  const SmplMotion& m = lab.secondPerson.motion;
  if (!m.poses.empty()) {
    out.imu.motion = m;
    out.imu.row.assign(ids.size(), -1);
    for (std::size_t i = 0; i < ids.size(); ++i)
      if (auto it = rowOfId.find(ids[i]);
          it != rowOfId.end() && it->second < static_cast<int>(m.poses.size()))
        out.imu.row[i] = it->second;
    out.imu.shaped = shapeBody(model, m.betas);
    const auto& times = seq.lidarTimes();
    out.performerIndex.assign(ids.size(), -1);
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const int r = out.imu.row[i];
      if (r < 0 || r >= static_cast<int>(m.trans.size())) continue;
      TimedPose p;
      p.time = i < times.size() ? times[i] : static_cast<double>(i);
      p.translation =
          m.trans[static_cast<std::size_t>(r)] + out.imu.shaped->joints.row(0).transpose();
      p.frameId = static_cast<int>(ids[i]);
      out.performerIndex[i] = static_cast<int>(out.performerTrajectory.size());
      out.performerTrajectory.push_back(p);
    }
  }
  std::unordered_map<std::int64_t, std::size_t> indexOfId;
  for (std::size_t i = 0; i < ids.size(); ++i) indexOfId[ids[i]] = i;
  out.humanPoints.assign(ids.size(), {});
  const auto& sp = lab.secondPerson;
  for (std::size_t k = 0; k < sp.pointFrame.size() && k < sp.pointClouds.size(); ++k)
    if (auto it = indexOfId.find(sp.pointFrame[k]); it != indexOfId.end())
      out.humanPoints[it->second] = sp.pointClouds[k];
  if (lab.rgbInfo) {
    out.intrinsics = lab.rgbInfo->camera;
    out.lidarToCamera = lab.rgbInfo->lidarToCamera;
  }
}

void readTruth(const Sequence& seq, const BodyModel& model, SceneLayerData& out) {
  const auto npz = groundTruthFile(seq.layout().root);
  if (seq.layout().groundTruthDir.empty() || !std::filesystem::exists(npz)) return;
  const GroundTruthMotion truth = readGroundTruth(npz);
  out.truth.motion = truth.motion;
  out.truth.row = truthRowsAt(truth, seq.lidarTimes(), seq.lidarTimeline().tolerance);
  out.truth.shaped = shapeBody(model, out.truth.motion.betas);
}

std::optional<VertexMatrix> skin(const BodyModel& model, const FrameMotion& m, int frame) {
  const int r = m.rowAt(frame);
  if (r < 0 || !m.shaped) return std::nullopt;
  const auto row = static_cast<std::size_t>(r);
  return evaluateFrame(model, *m.shaped, m.motion.poses[row], m.motion.trans[row], true).vertices;
}

}  // namespace

std::filesystem::path sceneMeshFile(const SequenceLayout& layout) {
  namespace fs = std::filesystem;
  const fs::path dir = layout.root / "lidar_data";
  std::error_code ec;
  const fs::path named = dir / (layout.name + "_mesh.ply");
  if (fs::is_regular_file(named, ec)) return named;
  std::vector<fs::path> found;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file(ec) && e.path().filename().string().ends_with("_mesh.ply"))
      found.push_back(e.path());
  std::sort(found.begin(), found.end());
  return found.empty() ? fs::path() : found.front();
}

SceneLayerData loadSceneLayerData(const Sequence& seq, const SceneLayerDataOptions& options,
                                  JobContext& job) {
  SceneLayerData out;
  auto attempt = [&out](const char* what, auto&& fn) {
    try {
      fn();
    } catch (const Cancelled&) {
      throw;
    } catch (const std::exception& e) {
      out.problems.push_back(std::string(what) + ": " + e.what());
      log::warning(out.problems.back());
    }
  };
  job.reportProgress(0.0, "body model");
  attempt("body model", [&] { out.bodyModel = loadBodyModel(options); });
  job.throwIfCancelled();
  if (out.bodyModel && !seq.layout().labels.empty()) {
    job.reportProgress(0.1, "labels");
    attempt("labels", [&] { readLabelParts(seq, *out.bodyModel, out); });
  }
  // A raw capture has no labels: its IMU body comes from the mocap npz.
  if (out.bodyModel && out.imu.empty() && !seq.layout().imuNpz.empty())
    attempt("IMU npz", [&] {
      out.imu = npzMotionOnLidarFrames(seq.layout().imuNpz, seq.lidarTimes(), *out.bodyModel);
    });
  if (out.bodyModel) attempt("ground truth", [&] { readTruth(seq, *out.bodyModel, out); });
  job.throwIfCancelled();
  if (options.loadSceneMap && !seq.layout().sceneMap.empty()) {
    SubJobContext lodJob(job, 0.2, 1.0);
    attempt("scene map", [&] {
      SceneLodOptions lod;
      const std::filesystem::path project =
          options.projectFile.empty() ? seq.layout().defaultProjectFile() : options.projectFile;
      lod.cacheDir = projectCacheDir(project, "lod");
      out.sceneLod =
          std::make_shared<const SceneLod>(openSceneLod(seq.layout().sceneMap, lod, lodJob));
    });
  }
  if (options.loadSceneMesh) {
    job.throwIfCancelled();
    attempt("scene mesh", [&] {
      out.sceneMeshPath = sceneMeshFile(seq.layout());
      if (!out.sceneMeshPath.empty())
        out.sceneMesh =
            std::make_shared<const TriangleMesh>(mapping::readMeshPly(out.sceneMeshPath));
    });
  }
  job.reportProgress(1.0, "done");
  return out;
}

BodyMeshes bodiesAt(const SceneLayerData& data, int frame, const FrameMotion* fitted) {
  BodyMeshes out;
  out.frame = frame;
  if (!data.bodyModel) return out;
  out.imu = skin(*data.bodyModel, data.imu, frame);
  out.truth = skin(*data.bodyModel, data.truth, frame);
  if (fitted) out.fitted = skin(*data.bodyModel, *fitted, frame);
  return out;
}

std::optional<Eigen::Matrix4d> cameraPoseAt(const Eigen::Matrix4d& lidarToCamera,
                                            const Trajectory& lidar, int frame) {
  if (frame < 0 || frame >= static_cast<int>(lidar.size())) return std::nullopt;
  const Eigen::Matrix4d lidarToWorld = lidar[static_cast<std::size_t>(frame)].isometry().matrix();
  return Eigen::Matrix4d(lidarToCamera * lidarToWorld.inverse());
}

}  // namespace s4d::pipeline
