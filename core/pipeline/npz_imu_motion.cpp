#include "core/pipeline/npz_imu_motion.h"

#include <cmath>

#include "core/mocap/bvh_to_smpl.h"

namespace s4d::pipeline {

FrameMotion npzMotionOnLidarFrames(const std::filesystem::path& npz,
                                   const std::vector<double>& lidarTimes, const BodyModel& model) {
  FrameMotion out;
  out.motion = mocap::readSmplMotionNpz(npz);
  const double rate = out.motion.framerate > 0 ? out.motion.framerate : 100.0;
  const long rows = static_cast<long>(out.motion.poses.size());
  out.row.assign(lidarTimes.size(), -1);
  for (std::size_t i = 0; i < lidarTimes.size(); ++i) {
    const long r = std::lround((lidarTimes[i] - lidarTimes.front()) * rate);
    if (r >= 0 && r < rows) out.row[i] = static_cast<int>(r);
  }
  if (!out.motion.poses.empty()) out.shaped = shapeBody(model, out.motion.betas);
  return out;
}

}  // namespace s4d::pipeline
