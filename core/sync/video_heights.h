#pragma once
// Jump apexes in the video timed in the world, not in the image. The camera rides on the
// scanning person's head: its own bobbing and tilting moves every image row, and the
// perspective bends the flight, so an apex timed on pixel rows is off by tens of
// milliseconds. Each detected point (the performer's COCO keypoints, else the bottom of the
// box) is lifted back to a world height: its ray, from the camera pose of the LiDAR
// trajectory at that instant (through lidar2cam and the stream's clock so far), meets the
// vertical plane through the performer (LiDAR points). The height then rises and falls as a
// ballistic flight with the known curvature g (refineFlightApex).

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/model/camera.h"
#include "core/model/detection.h"
#include "core/sync/clock_model.h"
#include "core/sync/peak_detection.h"

namespace s4d::sync {

// world -> camera at any master (LiDAR) time: the sensor poses interpolated (translation
// linearly, rotation by slerp; held beyond the ends) composed with lidar2cam.
class CameraPath {
 public:
  CameraPath() = default;
  // `times` ascending; `lidarToWorld[i]` the sensor pose at times[i] (lidar_traj rows).
  // Throws InvalidArgument when the lengths differ or the times do not increase.
  CameraPath(std::vector<double> times, std::vector<Eigen::Isometry3d> lidarToWorld,
             const Eigen::Isometry3d& lidarToCamera);
  bool empty() const { return times_.empty(); }
  Eigen::Isometry3d worldToCamera(double tMaster) const;
  // How far the sensor's step over the pose interval holding tMaster departs from the mean
  // of its two neighbours' steps (metres), when that interval is the most irregular of the
  // three, else 0. A smooth head motion gives ~1 mm; a step of the scanner's head between
  // two poses (which interpolation cannot follow) gives centimetres. 0 outside the poses.
  double poseKinkAt(double tMaster) const;

 private:
  std::vector<double> times_;
  std::vector<double> kinks_;  // per interval [times_[i], times_[i + 1]]
  std::vector<Eigen::Quaterniond> rotations_;
  std::vector<Eigen::Vector3d> positions_;
  Eigen::Isometry3d lidarToCamera_ = Eigen::Isometry3d::Identity();
};

// Normalized image coordinates (x/z, y/z) of a pixel: OpenCV's 5-coefficient distortion
// inverted by fixed-point iteration.
Eigen::Vector2d undistortPixel(const CameraIntrinsics& k, const Eigen::Vector2d& pixel);

// World z where the ray through `pixel` meets the vertical plane through `anchor` that faces
// the camera (normal: the horizontal direction camera -> anchor). NaN when the ray runs
// parallel to the plane or meets it behind the camera.
double liftedHeight(const CameraIntrinsics& k, const Eigen::Isometry3d& worldToCamera,
                    const Eigen::Vector2d& pixel, const Eigen::Vector3d& anchor);

// The performer in the video, per frame j (video time j / fps).
struct VideoObservations {
  CameraIntrinsics camera;  // with fps
  std::vector<std::optional<Box2d>> boxes;
  std::vector<std::optional<CocoSkeleton>> keypoints;  // empty, or one entry per frame
};

struct VideoApexOptions {
  double minConfidence = 0.3;  // keypoints below it are not used
  // Keypoints that move with the body in flight (head, shoulders, hips, knees, ankles); the
  // arms swing during a jump.
  std::vector<int> rigidKeypoints{0, 1, 2, 3, 4, 5, 6, 11, 12, 13, 14, 15, 16};
  int minKeypoints = 6;  // fewer usable keypoints: the frame is a gap for the keypoint signal
  // Use keypoints when at least this share of the frames in the window has them, else the
  // box bottoms (the two signals differ by a constant height: never mixed in one fit).
  double minKeypointShare = 0.6;
  // Fit every keypoint's lifted height as its own track sharing the apex
  // (refineFlightApexTracks); false: the per-frame mean of the keypoints present.
  bool keypointTracks = true;
  // The whole flight (0.5 s in the generator's script: 15 frames at 30 fps), and up to 2
  // frames dropped as outliers: a frame's camera pose comes from the LiDAR poses around it,
  // off by centimetres where the scanner steps (a 5.5 cm step moved one apex by 4-10 ms).
  FlightApexOptions flight{0.245, 9.81, 4, 6, 2, 3.0, 0.01};
  // Frames whose camera pose falls in an interval with a kink above this (metres, see
  // CameraPath::poseKinkAt) are gaps: the interpolated pose there is off by up to the
  // scanner's step (5.5 cm, 55 mm of camera height at one frame). 0 = keep every frame.
  double maxPoseKink = 0.01;
  // A re-timed apex further than this from the guess (seconds) is refused: the window
  // wandered off the flight (an image apex is off by tens of milliseconds, not more).
  double maxShift = 0.12;
};

struct VideoApex {
  bool valid = false;
  double time = 0;  // video clock
  bool fromKeypoints = false;
  int samples = 0;  // frames with a height in the window
};

// Re-times the video jump near `guess` (video seconds). `clock` maps video to master time
// (the fit so far: an error of a few frames changes the camera poses only slightly),
// `anchor` is a world point of the performer during the jump.
VideoApex liftedVideoApex(const VideoObservations& video, const CameraPath& camera,
                          const PiecewiseClock& clock, const Eigen::Vector3d& anchor, double guess,
                          const VideoApexOptions& options = {});

// The keypoints of the detection (from `candidates`, e.g. COCO results) in each frame that
// overlaps the performer's box there the most (IoU over 0.5); nullopt elsewhere.
std::vector<std::optional<CocoSkeleton>> performerKeypoints(
    const std::vector<std::optional<Box2d>>& performerBoxes,
    const std::vector<Detection>& candidates);

}  // namespace s4d::sync
