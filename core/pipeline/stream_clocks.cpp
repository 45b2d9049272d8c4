#include "core/pipeline/stream_clocks.h"

#include <array>
#include <cmath>
#include <limits>

#include "core/base/error.h"
#include "core/labels/dataset_params.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"
#include "core/sync/sync_session.h"

namespace s4d::pipeline {
namespace {

StreamClock fromKeys(const std::vector<double>& lidarKeys, const std::vector<double>& streamKeys,
                     double firstLidarTime) {
  if (!lidarKeys.empty() && !streamKeys.empty() && std::isfinite(lidarKeys.front()) &&
      std::isfinite(streamKeys.front()))
    return {constantClock(lidarKeys.front() - streamKeys.front()), "dataset_params"};
  return {constantClock(firstLidarTime), "first LiDAR frame"};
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

std::optional<sync::PiecewiseClock> readProjectClock(ProjectStore& store, ClockStream stream) {
  const auto keys =
      stream == ClockStream::Video ? std::array{"rgb", "video"} : std::array{"mocap", "imu"};
  for (const char* key : keys) {
    const auto text = store.get(annotation_kinds::kClockModel, key);
    if (!text) continue;
    auto clock = sync::parseClockValue(*text);
    if (!clock || clock->segments.empty())
      throw FormatError(store.file().string(),
                        std::string(annotation_kinds::kClockModel) + " '" + key +
                            "': not a clock model (offset, scale, segments)");
    return clock;
  }
  return std::nullopt;
}

void applyProjectClocks(ProjectStore& store, StreamClocks& clocks) {
  auto video = readProjectClock(store, ClockStream::Video);
  auto imu = readProjectClock(store, ClockStream::Imu);
  if (video) clocks.video = {std::move(*video), "project"};
  if (imu) clocks.imu = {std::move(*imu), "project"};
}

}  // namespace s4d::pipeline
