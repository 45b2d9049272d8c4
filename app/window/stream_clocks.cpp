#include "app/window/stream_clocks.h"

#include <cmath>
#include <limits>

#include "core/labels/dataset_params.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/sync/sync_session.h"

namespace s4d::app {
namespace {

StreamClock fromKeys(const std::vector<double>& lidarKeys, const std::vector<double>& streamKeys,
                     double firstLidarTime) {
  if (!lidarKeys.empty() && !streamKeys.empty() && std::isfinite(lidarKeys.front()) &&
      std::isfinite(streamKeys.front()))
    return {constantClock(lidarKeys.front() - streamKeys.front()), "dataset_params"};
  return {constantClock(firstLidarTime), "first LiDAR frame"};
}

bool readClock(ProjectStore& store, const char* key, StreamClock& out) {
  const auto text = store.get(annotation_kinds::kClockModel, key);
  if (!text) return false;
  auto clock = sync::parseClockValue(*text);
  if (!clock || clock->segments.empty()) return false;
  out = {std::move(*clock), "project"};
  return true;
}

}  // namespace

sync::PiecewiseClock constantClock(double offset, double drift) {
  sync::PiecewiseClock c;
  c.segments.push_back({-std::numeric_limits<double>::infinity(), {offset, drift}});
  return c;
}

StreamClocks defaultStreamClocks(const labels::DatasetParams* params, double firstLidarTime) {
  static const std::vector<double> none;
  StreamClocks c;
  c.video =
      fromKeys(params ? params->lidarSync : none, params ? params->rgbSync : none, firstLidarTime);
  c.imu = fromKeys(params ? params->lidarSync : none, params ? params->mocapSync : none,
                   firstLidarTime);
  return c;
}

void applyProjectClocks(ProjectStore& store, StreamClocks& clocks) {
  if (!readClock(store, "video", clocks.video)) readClock(store, "rgb", clocks.video);
  if (!readClock(store, "imu", clocks.imu)) readClock(store, "mocap", clocks.imu);
}

}  // namespace s4d::app
