#pragma once
// Which clock model maps each stream (video, IMU) onto master time (the LiDAR clock): the
// project's sync.clock when the annotator synchronised the sequence, else the public tools'
// rule from dataset_params.json (offset = first lidar key - first stream key), else the
// stream starting with the first LiDAR frame. Qt-free. The project's clock may be piecewise
// (a frame drop): every mapping goes through all of its segments.

#include <optional>
#include <string>

#include "core/sync/clock_model.h"

namespace s4d {
class ProjectStore;
namespace labels {
struct DatasetParams;
}
}  // namespace s4d

namespace s4d::pipeline {

// One segment over all stream times: t_master = (1 + drift) * t_stream + offset.
sync::PiecewiseClock constantClock(double offset, double drift = 0.0);

struct StreamClock {
  sync::PiecewiseClock model = constantClock(0.0);
  std::string source;  // "project", "dataset_params" or "first LiDAR frame"
};

struct StreamClocks {
  StreamClock video, imu;
};

// `params` may be null (no dataset_params.json).
StreamClocks defaultStreamClocks(const labels::DatasetParams* params, double firstLidarTime);

enum class ClockStream { Video, Imu };

// The project's sync.clock of a stream, the one reader of it: key "rgb" (as the sync session
// writes it), else "video", for the video; "mocap", else "imu", for the IMU ({"offset",
// "scale"} with t_master = scale * t + offset, and "segments" after a frame drop, read by
// sync::parseClockValue). nullopt when neither key is stored; FormatError naming the project
// file for a value that is not a clock model.
std::optional<sync::PiecewiseClock> readProjectClock(ProjectStore& store, ClockStream stream);

// Replaces each default by the project's clock of that stream where one is stored. Throws
// FormatError as readProjectClock (the defaults are then unchanged).
void applyProjectClocks(ProjectStore& store, StreamClocks& clocks);

}  // namespace s4d::pipeline
