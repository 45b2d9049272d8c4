#pragma once
// Which clock model maps each stream (video, IMU) onto master time (the LiDAR clock): the
// project's sync.clock when the annotator synchronised the sequence, else the public tools'
// rule from dataset_params.json (offset = first lidar key - first stream key), else the
// stream starting with the first LiDAR frame. Qt-free. The project's clock may be piecewise
// (a frame drop): every mapping goes through all of its segments.

#include <string>

#include "core/sync/clock_model.h"

namespace s4d {
class ProjectStore;
namespace labels {
struct DatasetParams;
}
}  // namespace s4d

namespace s4d::app {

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

// Replaces a default by the project's sync.clock of that stream (key "video" or "rgb",
// "imu" or "mocap": {"offset", "scale"} with t_master = scale * t + offset, and "segments"
// after a frame drop, read by sync::parseClockValue). Entries that cannot be read are
// skipped (the default stays).
void applyProjectClocks(ProjectStore& store, StreamClocks& clocks);

}  // namespace s4d::app
