#pragma once
// The project's camera calibration, read and written here and nowhere else: the keys of
// calib.intrinsics and calib.extrinsics (annotation_kinds.h) and their typed readers. The
// exporters, the fit's camera refinement, the video pane and the calibration dock all read
// the calibration through these functions. Qt-free.

#include <optional>
#include <string>

#include <Eigen/Core>

#include "core/calib/calibration_session.h"
#include "core/model/camera.h"

namespace s4d {
class ProjectStore;
}

namespace s4d::calib {

inline constexpr const char* kIntrinsicsKey = "camera";     // calib.intrinsics
inline constexpr const char* kExtrinsicsKey = "lidar2cam";  // calib.extrinsics
inline constexpr const char* kGroundKey = "ground";         // calib.ground
inline constexpr const char* kImuWorldKey = "R_WI";         // calib.imu_world

// {"fx","fy","cx","cy","width","height","dist": [k1,k2,p1,p2,k3]}
std::string intrinsicsValueJson(const CameraIntrinsics& camera);
// The stored intrinsics laid over `base` (width, height and dist are optional in the
// value); nullopt when the value is not that shape (a missing or non-finite number).
std::optional<CameraIntrinsics> parseIntrinsicsValue(const std::string& json,
                                                     const CameraIntrinsics& base = {});

// The stored lidar2cam; nullopt when the project has none. Throws FormatError naming the
// project file when the value is malformed.
std::optional<StoredExtrinsics> readStoredExtrinsics(ProjectStore& store);
// The stored intrinsics over `base`; nullopt when none. Throws FormatError as above.
std::optional<CameraIntrinsics> readStoredIntrinsics(ProjectStore& store,
                                                     const CameraIntrinsics& base = {});

// The project's intrinsics and lidar2cam laid over `camera` / `lidarToCamera` (the dataset's);
// what the project lacks stays as it is. Throws FormatError naming the project file for a
// malformed entry.
void applyStoredCalibration(ProjectStore& store, std::optional<CameraIntrinsics>& camera,
                            Eigen::Matrix4d& lidarToCamera);

}  // namespace s4d::calib
