#include "core/sequence/capture_status.h"

namespace s4d {

std::vector<CaptureHint> captureHints(const SequenceLayout& l) {
  std::vector<CaptureHint> out;
  const bool lidar = !l.lidarFramesDir.empty() && !l.lidarTrajectory.empty();
  const char* noLidar = "needs lidar_data/lidar_frames_rot/ and lidar_data/lidar_trajectory.txt";
  if (l.sceneMap.empty())
    out.push_back({"no scene map (lidar_data/*.ply or *.pcd)",
                   lidar ? "run Capture > Build scene map" : noLidar, lidar,
                   CaptureStep::BuildSceneMap});
  if (l.detectionsCoco.empty() && l.detectionsMot.empty() && l.labels.empty())
    out.push_back({"no detections or labels (no 2D boxes for the tracker)",
                   l.video.empty() ? "needs a video in rgb_data/"
                                   : "run Capture > Detect people, then Tracks > Ctrl+T",
                   !l.video.empty(), CaptureStep::DetectPeople});
  if (l.imuNpz.empty() && l.labels.empty())
    out.push_back(
        {"no IMU motion (mocap_data/*.npz or labels)",
         l.mocapBvh.empty() ? "needs a BVH in mocap_data/" : "run Capture > Convert BVH to SMPL",
         !l.mocapBvh.empty(), CaptureStep::ConvertBvh});
  if (l.labels.empty()) {
    const bool motion = !l.imuNpz.empty();
    out.push_back({"no labels (<seq>_labels.pkl: the sync, fit and export read them)",
                   !lidar   ? noLidar
                   : motion ? "run Capture > Write labels (again after the sync and R_WI)"
                            : "run Capture > Convert BVH to SMPL, then Capture > Write labels",
                   lidar && motion, CaptureStep::WriteLabels});
  }
  return out;
}

bool isRawCapture(const SequenceLayout& l) {
  return l.labels.empty() && l.datasetParams.empty();
}

}  // namespace s4d
