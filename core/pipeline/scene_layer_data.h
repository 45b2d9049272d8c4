#pragma once
// What the 3D view's layers show besides the LiDAR frame, gathered once per sequence off the
// GUI thread (Qt-free): the scene map's levels of detail, the performer's IMU motion and
// segmented points from the label file, the ground-truth motion of generated sequences, the
// camera's intrinsics and extrinsics, the scene's surface mesh (`map --mesh`), and the body
// model to skin them with. Per frame, bodiesAt() skins the motions (a few ms for an 8k-vertex
// body) and cameraPoseAt() gives cam_pose. Missing parts are listed in `problems`; the rest
// still loads.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/base/job.h"
#include "core/body/body_model.h"
#include "core/body/lbs.h"
#include "core/model/camera.h"
#include "core/model/pose.h"
#include "core/model/smpl_params.h"
#include "core/pointcloud/triangle_mesh.h"

namespace s4d {
class Sequence;
struct SceneLod;
struct SequenceLayout;
}  // namespace s4d

namespace s4d::pipeline {

struct SceneLayerDataOptions {
  bool loadSceneMap = true;
  bool loadSceneMesh = true;
  // SMPL-layout body model (.npz); empty: $S4D_SMPL_MODEL, else the procedural body the
  // synthetic generator uses (a stand-in for real captures without a model file).
  std::filesystem::path bodyModel;
  // The project file whose cache folder holds the scene map's levels of detail (built once,
  // beside the project); empty: the sequence's default project path.
  std::filesystem::path projectFile;
};

// A motion indexed by LiDAR frame: frame i has poses[row[i]] (row -1: no body there).
struct FrameMotion {
  SmplMotion motion;
  std::vector<int> row;  // per LiDAR frame
  std::optional<ShapedBody> shaped;
  bool empty() const { return motion.poses.empty(); }
  int rowAt(int frame) const {
    return frame >= 0 && frame < static_cast<int>(row.size()) ? row[static_cast<std::size_t>(frame)]
                                                              : -1;
  }
};

struct SceneLayerData {
  std::shared_ptr<const SceneLod> sceneLod;       // null without a scene map
  std::shared_ptr<const TriangleMesh> sceneMesh;  // null without sceneMeshFile()
  std::vector<Eigen::Vector3f> sceneMeshNormals;  // per vertex; may be empty (the layer computes)
  std::filesystem::path sceneMeshPath;
  std::shared_ptr<const BodyModel> bodyModel;
  FrameMotion imu;    // label file second_person pose + mocap_trans
  FrameMotion truth;  // ground_truth/smpl_gt.npz (generated sequences)
  // Per LiDAR frame: the performer's points (world), empty where none are labelled.
  std::vector<std::vector<Eigen::Vector3f>> humanPoints;
  std::optional<CameraIntrinsics> intrinsics;  // the label file's RGB_info
  Eigen::Matrix4d lidarToCamera = Eigen::Matrix4d::Identity();
  Trajectory performerTrajectory;   // the IMU pelvis per LiDAR frame that has one (LiDAR times)
  std::vector<int> performerIndex;  // per LiDAR frame: its pose in performerTrajectory, or -1
  std::vector<std::string> problems;
};

// Throws only Cancelled; every other failure becomes a problem line.
SceneLayerData loadSceneLayerData(const Sequence& sequence, const SceneLayerDataOptions& options,
                                  JobContext& job);

// The scene mesh `sloper4d-studio --headless map SEQ --mesh` writes beside the map:
// lidar_data/<seq>_mesh.ply, else the first lidar_data/*_mesh.ply; empty when there is none.
std::filesystem::path sceneMeshFile(const SequenceLayout& layout);

struct BodyMeshes {
  int frame = -1;
  std::optional<VertexMatrix> imu, truth, fitted;
};
// `fitted` (may be null): the accepted fits (accepted_fit_motion.h).
BodyMeshes bodiesAt(const SceneLayerData& data, int frame, const FrameMotion* fitted = nullptr);

// cam_pose (world -> OpenCV camera) = lidar2cam * world2lidar of that LiDAR frame's pose;
// nullopt for a frame the trajectory does not have.
std::optional<Eigen::Matrix4d> cameraPoseAt(const Eigen::Matrix4d& lidarToCamera,
                                            const Trajectory& lidar, int frame);

}  // namespace s4d::pipeline
