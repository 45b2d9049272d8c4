#include "core/calib/stored_calibration.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/project/annotation_kinds.h"
#include "core/project/project_store.h"

namespace s4d::calib {
namespace {

using nlohmann::json;

bool finiteNumber(const json& j, const char* key, double& out) {
  if (!j.contains(key) || !j[key].is_number()) return false;
  out = j[key].get<double>();
  return std::isfinite(out);
}

}  // namespace

std::string intrinsicsValueJson(const CameraIntrinsics& c) {
  return json{{"fx", c.fx},       {"fy", c.fy},         {"cx", c.cx},    {"cy", c.cy},
              {"width", c.width}, {"height", c.height}, {"dist", c.dist}}
      .dump();
}

std::optional<CameraIntrinsics> parseIntrinsicsValue(const std::string& text,
                                                     const CameraIntrinsics& base) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return std::nullopt;
  CameraIntrinsics c = base;
  if (!finiteNumber(j, "fx", c.fx) || !finiteNumber(j, "fy", c.fy) ||
      !finiteNumber(j, "cx", c.cx) || !finiteNumber(j, "cy", c.cy))
    return std::nullopt;
  for (const auto& [key, out] : {std::pair{"width", &c.width}, std::pair{"height", &c.height}}) {
    if (!j.contains(key)) continue;
    double v = 0;
    if (!finiteNumber(j, key, v) || v < 0) return std::nullopt;
    *out = static_cast<int>(v);
  }
  if (j.contains("dist")) {
    const json& d = j["dist"];
    if (!d.is_array() || d.size() != 5) return std::nullopt;
    for (std::size_t i = 0; i < 5; ++i) {
      if (!d[i].is_number() || !std::isfinite(d[i].get<double>())) return std::nullopt;
      c.dist[i] = d[i].get<double>();
    }
  }
  return c;
}

std::optional<StoredExtrinsics> readStoredExtrinsics(ProjectStore& store) {
  const auto text = store.get(annotation_kinds::kExtrinsics, kExtrinsicsKey);
  if (!text) return std::nullopt;
  auto e = parseExtrinsicsValue(*text);
  if (!e)
    throw FormatError(store.file().string(), std::string(annotation_kinds::kExtrinsics) + " '" +
                                                 kExtrinsicsKey +
                                                 "': matrix must hold 16 numbers, all finite");
  return e;
}

std::optional<CameraIntrinsics> readStoredIntrinsics(ProjectStore& store,
                                                     const CameraIntrinsics& base) {
  const auto text = store.get(annotation_kinds::kIntrinsics, kIntrinsicsKey);
  if (!text) return std::nullopt;
  auto c = parseIntrinsicsValue(*text, base);
  if (!c)
    throw FormatError(store.file().string(),
                      std::string(annotation_kinds::kIntrinsics) + " '" + kIntrinsicsKey +
                          "': needs finite fx, fy, cx, cy (and 5 numbers in dist, if given)");
  return c;
}

void applyStoredCalibration(ProjectStore& store, std::optional<CameraIntrinsics>& camera,
                            Eigen::Matrix4d& lidarToCamera) {
  if (auto c = readStoredIntrinsics(store, camera.value_or(CameraIntrinsics{}))) camera = *c;
  if (const auto e = readStoredExtrinsics(store)) lidarToCamera = e->lidarToCamera;
}

}  // namespace s4d::calib
