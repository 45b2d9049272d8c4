#include "core/pipeline/fit_preview_motion.h"

#include "core/pipeline/accepted_fit_motion.h"

namespace s4d::pipeline {

FrameMotion fitPreviewMotion(const SceneLayerData& data, ProjectStore& store,
                             const pipeline::FitRecord* extra) {
  FrameMotion out = acceptedFitMotion(data, store);
  if (!extra || data.imu.empty()) return out;
  if (out.empty()) {
    out.motion = data.imu.motion;
    out.shaped = data.imu.shaped;
    out.row.assign(data.imu.row.size(), -1);
  }
  const int rows = static_cast<int>(out.motion.poses.size());
  for (std::size_t i = 0; i < extra->poses.size(); ++i) {
    const int r = extra->first + static_cast<int>(i);
    if (r < 0 || r >= rows) continue;
    out.motion.poses[static_cast<std::size_t>(r)] = extra->poses[i];
    out.motion.trans[static_cast<std::size_t>(r)] = extra->trans[i];
  }
  for (std::size_t f = 0; f < out.row.size(); ++f) {
    const int r = data.imu.row[f];
    if (r >= extra->first && r <= extra->last) out.row[f] = r;
  }
  return out;
}

std::vector<int> lidarFrameOfRow(const FrameMotion& imu) {
  std::vector<int> out(imu.motion.poses.size(), -1);
  for (std::size_t f = 0; f < imu.row.size(); ++f) {
    const int r = imu.row[f];
    if (r >= 0 && static_cast<std::size_t>(r) < out.size() && out[static_cast<std::size_t>(r)] < 0)
      out[static_cast<std::size_t>(r)] = static_cast<int>(f);
  }
  return out;
}

}  // namespace s4d::pipeline
