#pragma once
// The raw-capture steps as plain functions over a job context, shared by the headless
// commands (map, detect, bvh2smpl) and the studio's Capture menu: each writes its output
// where the sequence discovery (sequence_layout.h) finds it again, so reopening the
// sequence shows the result. Qt-free; long work reports progress and honours cancel.

#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "core/base/job.h"
#include "core/detect/hog_person_detector.h"
#include "core/detect/video_detection.h"
#include "core/mapping/refined_trajectory.h"
#include "core/mapping/scene_map.h"
#include "core/mapping/scene_mesh.h"
#include "core/mocap/bvh_to_smpl.h"

namespace s4d::pipeline {

// <seq>/lidar_data/<seq>_map.pcd and <seq>/lidar_data/<seq>_mesh.ply.
std::filesystem::path defaultMapPath(const std::filesystem::path& sequence);
std::filesystem::path defaultMeshPath(const std::filesystem::path& sequence);
// <seq>/<seq>_detections_hog_mot.txt (or _coco.json).
std::filesystem::path defaultDetectionsPath(const std::filesystem::path& sequence, bool coco);
// <folder>/<video stem>_detections_hog_mot.txt (or _coco.json) beside a video file.
std::filesystem::path defaultVideoDetectionsPath(const std::filesystem::path& video, bool coco);
// <bvh folder>/<bvh stem>.npz: mocap_data/<seq>_second.npz, the IMU motion the studio reads.
std::filesystem::path defaultMotionPath(const std::filesystem::path& bvh);

struct MapBuildRequest {
  std::filesystem::path sequence;
  mapping::SceneMapOptions map;
  bool mesh = false;
  mapping::SceneMeshOptions meshOptions;
  std::filesystem::path out, meshOut;  // empty: the defaults above
  bool overwrite = false;              // false: an existing output is an InvalidArgument
  // The project's traj.refined entries (readRefinedPoses): the accepted ones replace the
  // file's poses and their frames' points move with them (MapInput::useRefinedPoses).
  std::vector<mapping::RefinedPose> refined;
};

struct MapBuildOutcome {
  std::filesystem::path map, mesh;  // mesh empty without one
  std::size_t frames = 0, points = 0;
  std::size_t refinedFrames = 0;  // frames built at an accepted refined pose
  mapping::SceneMapStats stats;
  mapping::SceneMeshStats meshStats;
  double seconds = 0;
};

// Streams the frames into the carved voxel map (binary PCD) and, when asked, its TSDF mesh
// (binary PLY). Throws FormatError naming the file for bad input, InvalidArgument for bad
// options or an output that exists without `overwrite`, Cancelled when cancelled (nothing
// is written then).
MapBuildOutcome buildSceneMapFiles(const MapBuildRequest& request, JobContext& job);

struct DetectRequest {
  std::filesystem::path sequence;  // its video (SequenceLayout::video)
  std::filesystem::path video;     // or this video file (out defaults to beside it)
  detect::VideoDetectionOptions run;
  // imageScale <= 0: chosen from the video height (frames resized to about 540 px tall).
  detect::HogDetectorOptions hog = [] {
    detect::HogDetectorOptions h;
    h.imageScale = 0;
    return h;
  }();
  bool coco = false;          // false: MOT text
  std::filesystem::path out;  // empty: defaultDetectionsPath
  bool overwrite = false;
};

struct DetectOutcome {
  std::filesystem::path video, out;
  detect::VideoDetectionResult result;
  std::string detector;
  double imageScale = 1;  // the scale used
};

// HOG people detection over the sequence's video, written as MOT (or COCO results).
DetectOutcome detectPeopleToFile(const DetectRequest& request, JobContext& job);

struct BvhConvertRequest {
  std::filesystem::path bvh;
  std::filesystem::path out;  // empty: defaultMotionPath
  mocap::BvhToSmplOptions options;
  bool overwrite = false;
};

struct BvhConvertOutcome {
  std::filesystem::path out;
  mocap::BvhToSmplResult result;
  // Per SMPL joint, the BVH joint driving it ("<parent>/End" for an end site; empty: none).
  std::array<std::string, mocap::kSmplJointCount> sourceJoints;
};

// BVH -> SMPL poses and translation, written as the mocap npz.
BvhConvertOutcome convertBvhToFile(const BvhConvertRequest& request, JobContext& job);

}  // namespace s4d::pipeline
