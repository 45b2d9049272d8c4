#pragma once
// Trajectory check by scan-to-map registration: each checked frame (voxel-downsampled, in
// the sensor frame) is registered against the map built from the frames before it, starting
// from its given pose; the disagreement between the given and the registered pose is
// reported per frame and frames above the thresholds are flagged. Registered poses place
// the frames in the growing map, so one bad pose does not spoil the map for later frames.
//
// The frames of a SLOPER4D folder are in world coordinates, placed there with the given
// poses: a wrong pose moves its frame with it, and the registration finds the correction.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/base/job.h"
#include "core/mapping/map_input.h"
#include "core/mapping/registration.h"

namespace s4d::mapping {

struct TrajectoryCheckOptions {
  double translationThreshold = 0.10;  // metres: flagged above this
  double rotationThresholdDeg = 1.0;   // degrees: flagged above this
  int stride = 1;                      // check every k-th frame
  std::size_t beginFrame = 0;          // first frame checked (it seeds the map)
  std::size_t endFrame = 0;            // one past the last frame checked; 0 = to the end
  double scanVoxel = 0.2;              // downsampling of each checked frame
  double mapVoxel = 0.1;               // voxel of the map built so far
  double localMapRadius = 40.0;        // metres around the given pose taken as the target
  int targetRefreshFrames = 10;        // rebuild the target after this many checked frames
  double minFitness = 0.3;             // below: the registration failed (the frame is flagged)
  RegistrationOptions registration = [] {
    RegistrationOptions r;
    r.voxelSize = 0;  // the scan and the map are already voxelized
    r.maxCorrespondenceDistance = 1.0;
    r.maxIterations = 40;
    r.inlierDistance = 0.3;
    return r;
  }();
  // Throws InvalidArgument naming the first bad field.
  void check() const;
};

struct FrameCheck {
  std::size_t frame = 0;  // index into the input's frames
  int frameId = -1;       // the trajectory's frame_id
  double time = 0;
  double translationError = 0;  // metres between the given and the registered position
  double rotationErrorDeg = 0;  // angle of the relative rotation
  double fitness = 0;
  bool converged = false;
  bool flagged = false;
  std::string problem;                                           // why flagged (empty otherwise)
  Eigen::Isometry3d given = Eigen::Isometry3d::Identity();       // sensor -> world
  Eigen::Isometry3d registered = Eigen::Isometry3d::Identity();  // sensor -> world
};

struct TrajectoryCheckResult {
  std::vector<FrameCheck> frames;  // checked frames in order (the first seeds the map)
  std::size_t flaggedCount() const;
  double seconds = 0;
};

TrajectoryCheckResult checkTrajectory(const MapInput& input, const TrajectoryCheckOptions& options,
                                      JobContext& job);

}  // namespace s4d::mapping
