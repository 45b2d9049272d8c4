#pragma once
// Camera refinement of a fitted segment: the video frames whose LiDAR time falls in the
// segment, the fitted body at the nearest LiDAR frame, the performer's box and keypoints of
// the label file (RGB_frames bbox / skel_2d) and its calibrated cam_pose as the start.

#include <filesystem>
#include <optional>
#include <vector>

#include "core/fit/camera_refinement.h"
#include "core/fit/fit_input.h"

namespace s4d::fit {

// What the label file says about the video: intrinsics and, per video frame, the LiDAR time,
// the calibrated world -> camera pose, the performer's box and keypoints (nullopt: none).
struct VideoFitInput {
  CameraIntrinsics camera;
  Eigen::Matrix4d lidarToCamera = Eigen::Matrix4d::Identity();  // what cam_pose was made with
  std::vector<double> lidarTimes;
  std::vector<std::optional<Eigen::Isometry3d>> camPose;
  std::vector<std::optional<Box2d>> boxes;
  std::vector<std::optional<CocoSkeleton>> keypoints;
};

// From <seq>_labels.pkl (RGB_info, RGB_frames). Throws FormatError naming the file when it
// has no RGB_info / RGB_frames or their lengths differ.
VideoFitInput loadVideoFitInput(const std::filesystem::path& sequenceDir);

// Re-bases every cam_pose on another calibrated lidar2cam (the project's):
// cam_pose' = lidar2cam' * lidar2cam^-1 * cam_pose.
void rebaseVideoCalibration(VideoFitInput& video, const Eigen::Matrix4d& lidarToCamera);

struct SegmentCameraResult {
  std::vector<int> videoFrames;               // 0-based video frame of each entry
  std::vector<CameraFrameRefinement> frames;  // one per video frame
  int refinedFrames = 0;
  int gatedFrames = 0;  // with keypoints, but the gate kept the calibrated pose
  // px, mean over the frames with keypoints (refined or gated)
  double keypointRmsBefore = 0, keypointRmsAfter = 0;
};

// Refines the camera on the video frames of input rows first..last, with the body of
// poses/trans (which start at input row `motionFirst`).
SegmentCameraResult refineSegmentCamera(const VideoFitInput& video, const FitInput& input,
                                        const std::vector<SmplPose>& poses,
                                        const std::vector<Eigen::Vector3d>& trans, int motionFirst,
                                        int first, int last, const CameraRefinementOptions& options,
                                        JobContext& job);

}  // namespace s4d::fit
