#pragma once
// The labels skeleton of a raw capture: <seq>_labels.pkl in the FORMATS.md layout, built from
// what a raw capture has (the LiDAR frames and trajectory, the mocap npz of Convert BVH to
// SMPL) and what the annotator set in the project (the IMU clock of the sync, R_WI of the
// calibration, the accepted refined poses). Every reader of labels (fit, export, eval, sync,
// the studio's views) then works on the raw capture through its one labels path. Written
// again after the sync or the calibration changed, it re-samples the IMU motion with them.
//
//   frame_num                LiDAR frames (time order) the IMU motion covers under the clock
//   first_person lidar_traj  the sensor trajectory with the accepted refinements in place
//   first_person pose/...    empty (0 rows): the scanning person wears no mocap here
//   second_person pose/      the npz motion at the mocap frame nearest each LiDAR frame
//     mocap_trans, trans     (sync::nearestStreamFrame), placed in the LiDAR world by R_WI,
//                            which maps the IMU trans onto the performer's LiDAR centroid: the
//                            pelvis goes to R * trans + t, the body turned by R about it
//   second_person point_*    the performer's points: <seq>_human_points.json when present,
//                            else segmented now (IMU-guided, written to that file), moved
//                            with their frame's refined pose
// Qt-free; long work reports progress and honours cancel.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/base/job.h"
#include "core/labels/labels.h"
#include "core/mapping/refined_trajectory.h"
#include "core/points/sequence_human_segmenter.h"
#include "core/sync/clock_model.h"

namespace s4d {
class ProjectStore;
}

namespace s4d::pipeline {

struct CaptureLabelsRequest {
  std::filesystem::path sequence;
  std::filesystem::path out;        // empty: <seq>/<seq>_labels.pkl
  std::filesystem::path motionNpz;  // empty: the sequence's mocap_data/*.npz
  std::filesystem::path modelNpz;   // SMPL-layout body model; empty: the procedural body
  // The IMU (mocap) clock, t_lidar = f(t_mocap); nullopt: the mocap is taken to start with the
  // first LiDAR frame (the studio's default before sync).
  std::optional<sync::PiecewiseClock> mocapClock;
  // IMU -> world (calib.imu_world R_WI with its translation); nullopt: identity.
  std::optional<Eigen::Isometry3d> imuToWorld;
  std::vector<mapping::RefinedPose> refined;  // accepted ones replace the file's poses
  points::SequenceSegmentationOptions segmentation;
  bool resegment = false;  // true: segment again even when <seq>_human_points.json exists
  bool overwrite = false;  // false: an existing output is an InvalidArgument
};

// Fills mocapClock (sync.clock "mocap", else "imu"), imuToWorld (calib.imu_world "R_WI") and
// refined (traj.refined) from the project. Throws FormatError naming the project file for an
// entry that is not the documented shape.
void readProjectInputs(ProjectStore& store, CaptureLabelsRequest& request);

struct CaptureLabelsOutcome {
  std::filesystem::path out, humanPoints;
  std::size_t lidarFrames = 0;     // in the sequence
  std::size_t labelledFrames = 0;  // frame_num (covered by the IMU motion)
  std::size_t pointFrames = 0;     // frames with performer points
  std::size_t refinedFrames = 0;   // frames at an accepted refined pose
  bool synced = false;             // the project's IMU clock was used
  bool placed = false;             // R_WI was applied
  bool segmented = false;          // the points were segmented now (not read from the file)
  std::vector<std::string> notes;  // what was assumed, for the user
};

// The labels (nothing written but the segmentation file when it is made). Throws FormatError
// naming the file for missing or bad input (no frames, no trajectory, no npz, a trajectory
// that does not pair with the frames, an IMU motion that covers no LiDAR frame),
// InvalidArgument for bad options, Cancelled on cancel.
labels::Labels buildCaptureLabels(const CaptureLabelsRequest& request, JobContext& job,
                                  CaptureLabelsOutcome* outcome = nullptr);

// buildCaptureLabels written atomically to request.out (default <seq>/<seq>_labels.pkl).
CaptureLabelsOutcome writeCaptureLabels(const CaptureLabelsRequest& request, JobContext& job);

// <seq>/<seq>_labels.pkl.
std::filesystem::path defaultLabelsPath(const std::filesystem::path& sequence);

}  // namespace s4d::pipeline
