#include "app/window/stream_clocks.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/labels/dataset_params.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"

namespace s4d::app {
namespace {

StreamClock fromKeys(const std::vector<double>& lidarKeys, const std::vector<double>& streamKeys,
                     double firstLidarTime) {
  if (!lidarKeys.empty() && !streamKeys.empty() && std::isfinite(lidarKeys.front()) &&
      std::isfinite(streamKeys.front()))
    return {{lidarKeys.front() - streamKeys.front(), 0.0}, "dataset_params"};
  return {{firstLidarTime, 0.0}, "first LiDAR frame"};
}

bool readClock(ProjectStore& store, const char* key, StreamClock& out) {
  const auto text = store.get(annotation_kinds::kClockModel, key);
  if (!text) return false;
  const auto j = nlohmann::json::parse(*text, nullptr, false);
  if (!j.is_object() || !j.contains("offset") || !j["offset"].is_number()) return false;
  sync::ClockModel m;
  m.offset = j["offset"].get<double>();
  if (j.contains("scale") && j["scale"].is_number())
    m.drift = j["scale"].get<double>() - 1.0;
  else if (j.contains("drift") && j["drift"].is_number())
    m.drift = j["drift"].get<double>();
  if (!std::isfinite(m.offset) || !std::isfinite(m.drift)) return false;
  out = {m, "project"};
  return true;
}

}  // namespace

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
