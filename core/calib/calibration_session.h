#pragma once
// The annotator's camera calibration as the project stores it (annotation_kinds.h):
//   calib.correspondence "<id>"  -> {"frame": video frame, "lidar_frame": LiDAR frame,
//                                   "pixel": [u, v], "point": [x, y, z] (world)}
//   calib.extrinsics "lidar2cam" -> {"matrix": 16 numbers row-major, plus the solve's
//                                   "pairs", "inliers", "inlier_rms_px", "method"}
//   calib.ground "ground"        -> {"normal": [nx, ny, nz], "d": offset, plus "height",
//                                   "tilt_deg", "inliers", "inlier_rms", "R_WL" (9 numbers)}
//   calib.imu_world "R_WI"       -> {"matrix": 9 numbers row-major, plus "yaw_deg",
//                                   "translation" [x, y, z], "rms_xy", "samples"}
// Every edit is one Command handed to the caller's push function (UndoStack::push headless,
// ProjectSession::push in the GUI). The solve is the headless `pnp` command's
// (solveLidarToCamera): pairs picked on one LiDAR frame give the same numbers. Qt-free.

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/calib/imu_alignment.h"
#include "core/calib/pnp_solver.h"
#include "core/model/pose.h"

namespace s4d {
class Command;
class ProjectStore;
}  // namespace s4d

namespace s4d::points {
struct GroundPlane;
}

namespace s4d::calib {

struct CalibPair {
  std::string key;      // calib.correspondence key
  int videoFrame = -1;  // the video frame the pixel was picked on
  int lidarFrame = -1;  // the LiDAR frame (time order) shown when it was picked
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // world
};

enum class PnpMethod { RansacLm, EpnpLm };
const char* methodName(PnpMethod method);  // "ransac+lm", "epnp+lm"

struct CalibSolve {
  PnpResult result;
  std::vector<std::string> keys;  // pair key of each residual, in order
  int referenceFrame = 0;         // the LiDAR frame whose pose makes lidar2cam
  PnpMethod method = PnpMethod::RansacLm;
  const PnpResidual* residualOf(const std::string& key) const;
};

struct StoredExtrinsics {
  Eigen::Matrix4d lidarToCamera = Eigen::Matrix4d::Identity();
  int pairs = 0, inliers = 0;  // 0 when the value does not say
  double inlierRmsPx = 0;
};

struct StoredGround {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double d = 0;  // normal . p + d = 0
  double tiltDeg = 0, inlierRms = 0;
  int inliers = 0;
  double height() const { return -d; }  // the plane's height after R_WL levels it
};

struct StoredImuWorld {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double yawDeg = 0, rmsXY = 0;
  int samples = 0;
};

// The pairs as solveLidarToCamera takes them, in the world of `referenceFrame`: a pair
// picked on another LiDAR frame f moves with the sensor (p' = T_ref * T_f^-1 * p), so pairs
// of several frames constrain one lidar2cam. Pairs of the reference frame are copied as they
// are. Throws InvalidArgument when a pair's frame has no trajectory pose.
std::vector<Correspondence> solveInputs(const std::vector<CalibPair>& pairs,
                                        const Trajectory& trajectory, int referenceFrame);
// The LiDAR frame most pairs were picked on (the lowest of a tie); 0 without pairs.
int referenceFrameOf(const std::vector<CalibPair>& pairs);

// Frames where both an IMU root position and a LiDAR performer position exist (nullopt
// marks a missing one), aligned by alignImuToWorld. Throws InvalidArgument as it does.
ImuAlignment alignImuToPerformer(const std::vector<std::optional<Eigen::Vector3d>>& imu,
                                 const std::vector<std::optional<Eigen::Vector3d>>& lidar,
                                 const ImuAlignmentOptions& options = {});

class CalibrationSession {
 public:
  using Push = std::function<void(std::unique_ptr<Command>)>;
  // Reads the stored values now; call reload() after the store changed (undo, redo).
  CalibrationSession(ProjectStore& store, Push push);
  ~CalibrationSession();

  void reload();
  // Stored pairs by key number (entries that cannot be read are skipped and counted).
  const std::vector<CalibPair>& pairs() const { return pairs_; }
  const CalibPair* find(const std::string& key) const;
  int unreadableEntries() const { return unreadable_; }
  const std::optional<StoredExtrinsics>& extrinsics() const { return extrinsics_; }
  const std::optional<StoredGround>& ground() const { return ground_; }
  const std::optional<StoredImuWorld>& imuWorld() const { return imuWorld_; }

  // Each pushes one undo step and reloads. Throws InvalidArgument for a pixel or point that
  // is not finite, a negative frame or an unknown key.
  std::string addPair(int videoFrame, int lidarFrame, const Eigen::Vector2d& pixel,
                      const Eigen::Vector3d& point);
  void replacePair(const std::string& key, int videoFrame, int lidarFrame,
                   const Eigen::Vector2d& pixel, const Eigen::Vector3d& point);
  void deletePair(const std::string& key);

  // Solves lidar2cam from the stored pairs (nothing is stored). Throws DegenerateInput for
  // too few, collinear or inconsistent pairs, InvalidArgument for bad intrinsics or a pair
  // whose frame has no pose.
  CalibSolve solve(const CameraIntrinsics& camera, const Trajectory& trajectory,
                   PnpMethod method = PnpMethod::RansacLm, PnpOptions options = {}) const;
  void storeExtrinsics(const CalibSolve& solve);

  void storeGround(const points::GroundPlane& plane);
  // The stored plane with its height changed (d = -height). Throws InvalidArgument when no
  // plane is stored or the height is not finite.
  void setGroundHeight(double height);
  void storeImuWorld(const ImuAlignment& alignment, int samples);

 private:
  void push(std::unique_ptr<Command> command);
  std::string freeKey() const;

  ProjectStore& store_;
  Push push_;
  std::vector<CalibPair> pairs_;
  std::optional<StoredExtrinsics> extrinsics_;
  std::optional<StoredGround> ground_;
  std::optional<StoredImuWorld> imuWorld_;
  int unreadable_ = 0;
};

// Stored values (JSON text) and their readers (nullopt: not the expected shape).
std::string pairValueJson(const CalibPair& pair);
std::optional<CalibPair> parsePairValue(const std::string& key, const std::string& json);
std::optional<StoredExtrinsics> parseExtrinsicsValue(const std::string& json);
std::optional<StoredGround> parseGroundValue(const std::string& json);
std::optional<StoredImuWorld> parseImuWorldValue(const std::string& json);

}  // namespace s4d::calib
