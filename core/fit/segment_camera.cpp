#include "core/fit/segment_camera.h"

#include <algorithm>
#include <cmath>

#include "core/base/error.h"
#include "core/body/lbs.h"
#include "core/labels/labels.h"
#include "core/sequence/sequence_layout.h"

namespace s4d::fit {

VideoFitInput loadVideoFitInput(const std::filesystem::path& sequenceDir) {
  const SequenceLayout layout = discoverSequence(sequenceDir);
  if (layout.labels.empty())
    throw FormatError(sequenceDir.string(), "no <seq>_labels.pkl in the sequence folder");
  const labels::Labels lab = labels::readLabels(layout.labels);
  const std::string file = layout.labels.string();
  if (!lab.rgbInfo || !lab.rgbFrames)
    throw FormatError(file, "no RGB_info / RGB_frames to refine the camera with");
  const labels::RgbFrames& rf = *lab.rgbFrames;
  const std::size_t m = rf.lidarTstamps.size();
  if (rf.camPose.size() != m || rf.bbox.size() != m || rf.skel2d.size() != m)
    throw FormatError(file,
                      "RGB_frames lidar_tstamps, cam_pose, bbox and skel_2d differ in length");
  VideoFitInput v;
  v.camera = lab.rgbInfo->camera;
  v.lidarToCamera = lab.rgbInfo->lidarToCamera;
  if (!v.camera.valid()) throw FormatError(file, "RGB_info has no valid intrinsics");
  v.lidarTimes = rf.lidarTstamps;
  v.boxes = rf.bbox;
  v.keypoints = rf.skel2d;
  v.camPose.resize(m);
  for (std::size_t j = 0; j < m; ++j)
    if (rf.camPose[j] && rf.camPose[j]->allFinite())
      v.camPose[j] = Eigen::Isometry3d(*rf.camPose[j]);
  return v;
}

void rebaseVideoCalibration(VideoFitInput& video, const Eigen::Matrix4d& lidarToCamera) {
  if (!lidarToCamera.allFinite())
    throw InvalidArgument("camera refinement: the new lidar2cam is not finite");
  const Eigen::Isometry3d change(lidarToCamera * video.lidarToCamera.inverse());
  for (auto& pose : video.camPose)
    if (pose) *pose = change * *pose;
  video.lidarToCamera = lidarToCamera;
}

SegmentCameraResult refineSegmentCamera(const VideoFitInput& video, const FitInput& input,
                                        const std::vector<SmplPose>& poses,
                                        const std::vector<Eigen::Vector3d>& trans, int motionFirst,
                                        int first, int last, const CameraRefinementOptions& options,
                                        JobContext& job) {
  if (first < motionFirst || last - motionFirst >= static_cast<int>(poses.size()) ||
      poses.size() != trans.size() || last >= static_cast<int>(input.frames.size()))
    throw InvalidArgument("camera refinement: the segment lies outside the fitted motion");
  SegmentCameraResult out;
  const double t0 = input.frames[first].time, t1 = input.frames[last].time;
  const ShapedBody shaped = shapeBody(*input.model, input.betas);
  std::vector<CameraFrameObservation> obs;
  for (std::size_t j = 0; j < video.lidarTimes.size(); ++j) {
    const double t = video.lidarTimes[j];
    if (!std::isfinite(t) || t < t0 || t > t1 || !video.camPose[j]) continue;
    // The nearest fitted LiDAR frame in time.
    int best = first;
    for (int i = first; i <= last; ++i)
      if (std::abs(input.frames[i].time - t) < std::abs(input.frames[best].time - t)) best = i;
    CameraFrameObservation f;
    f.worldToCamera = *video.camPose[j];
    f.box = video.boxes[j];
    f.keypoints = video.keypoints[j];
    if (f.box || f.keypoints) {
      const std::size_t k = static_cast<std::size_t>(best - motionFirst);
      const BodyFrame b =
          evaluateFrame(*input.model, shaped, poses[k], trans[k], f.box.has_value());
      for (int q = 0; q < 24; ++q) f.joints[q] = b.joints.row(q).transpose();
      for (Eigen::Index v = 0; v < b.vertices.rows(); v += 4)  // enough for the bounds
        f.boxVertices.push_back(b.vertices.row(v).transpose());
    }
    out.videoFrames.push_back(static_cast<int>(j));
    obs.push_back(std::move(f));
  }
  out.frames = refineCameraPerFrame(video.camera, obs, options, job);
  int measured = 0;  // frames with keypoints, refined or kept by the gate
  for (const auto& r : out.frames) {
    if (r.keypointsUsed == 0 || !(r.refined || r.gated)) continue;
    ++(r.refined ? out.refinedFrames : out.gatedFrames);
    ++measured;
    out.keypointRmsBefore += r.keypointRmsBefore;
    out.keypointRmsAfter += r.keypointRmsAfter;
  }
  if (measured) {
    out.keypointRmsBefore /= measured;
    out.keypointRmsAfter /= measured;
  }
  return out;
}

}  // namespace s4d::fit
