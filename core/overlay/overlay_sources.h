#pragma once
// Everything a sequence offers for video overlays, read once (on a worker) and then used
// read-only for any frame: the camera (RGB_info), 2D tracks and skeletons per video frame,
// the performer's track, human points and SMPL motion per LiDAR frame, and the body model.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/body/body_model.h"
#include "core/body/lbs.h"
#include "core/model/camera.h"
#include "core/model/detection.h"
#include "core/model/point_cloud.h"
#include "core/model/pose.h"
#include "core/model/smpl_params.h"
#include "core/overlay/overlay_primitives.h"

namespace s4d::labels {
struct Labels;
}

namespace s4d::overlay {

struct OverlayFiles {
  std::filesystem::path labels;          // <seq>_labels.pkl (camera, human points, motion)
  std::filesystem::path datasetParams;   // dataset_params.json (camera when labels lack it)
  std::filesystem::path detectionsMot;   // tracks with IDs
  std::filesystem::path detectionsCoco;  // boxes and skeletons
  std::filesystem::path bodyModel;       // SMPL-layout npz; empty: the procedural body
};

struct OverlayInputs {
  std::optional<CameraIntrinsics> camera;
  Eigen::Matrix4d lidarToCamera = Eigen::Matrix4d::Identity();
  Trajectory lidarTrajectory;  // per LiDAR frame (index = frame)
  // Per video frame: tracked boxes (MOT, else COCO) and skeletons (COCO with keypoints;
  // their trackId is the MOT ID when the two files list the same detections in order).
  std::vector<std::vector<Detection>> boxesByVideoFrame;
  std::vector<std::vector<Detection>> skeletonsByVideoFrame;
  int performerTrack = -1;  // the track that follows the labels' performer boxes
  // Per LiDAR frame: the performer's points (world) and its SMPL parameters, when known.
  std::vector<std::vector<Eigen::Vector3f>> performerPoints;
  std::vector<int> motionIndexOfLidarFrame;  // -1 where the motion has no frame
  SmplMotion performerMotion;
  std::shared_ptr<const BodyModel> body;
  ShapedBody shapedBody;
  std::vector<std::array<int, 2>> bodyEdges;
  std::vector<std::string> notes;  // what is missing and why (never fatal)
};

// Reads what exists; a missing file leaves its part empty with a note. A file that exists
// but is broken throws FormatError naming it. `lidarFrameCount` sizes the per-frame tables.
// `labels`, when given, is the already read files.labels (it is not read again); `body`, when
// given, is the model to skin with (files.bodyModel is then not loaded).
OverlayInputs loadOverlayInputs(const OverlayFiles& files, const Trajectory& lidarTrajectory,
                                std::size_t lidarFrameCount, const labels::Labels* labels = nullptr,
                                std::shared_ptr<const BodyModel> body = nullptr);

// The track whose boxes overlap the reference boxes (one per video frame: the labels'
// performer boxes placed on the video frame their RGB_frames file_basename names) most often with
// IoU >= 0.5; else the track present in most frames.
int findPerformerTrack(const std::vector<std::vector<Detection>>& boxesByFrame,
                       const std::vector<std::optional<Box2d>>& referenceBoxes);

// The project's 2D tracks for the boxes layer: when a request carries them they are the only
// boxes drawn (the sequence's detection files are not), so an edited box shows as stored.
struct TrackBoxes {
  std::vector<std::vector<Detection>> byVideoFrame;
  int performerTrack = -1;
};

struct OverlayRequest {
  int videoFrame = -1;
  int lidarFrame = -1;                     // the LiDAR frame at the same master time
  const PointCloud* lidarCloud = nullptr;  // that frame's points, when the LiDAR layer is on
  OverlayLayers layers;
  double minKeypointConfidence = 0.2;
  // The project's calibration (calib.intrinsics / calib.extrinsics), replacing the inputs'
  // camera and lidar2cam where set.
  std::optional<CameraIntrinsics> camera;
  std::optional<Eigen::Matrix4d> lidarToCamera;
  const TrackBoxes* trackBoxes = nullptr;  // replaces the inputs' boxes where set
};

FrameOverlay buildFrameOverlay(const OverlayInputs& inputs, const OverlayRequest& request);

}  // namespace s4d::overlay
