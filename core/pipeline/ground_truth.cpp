#include "core/pipeline/ground_truth.h"

#include <algorithm>
#include <cmath>

#include "core/base/error.h"
#include "core/fit/fit_input.h"
#include "core/npz/npz.h"
#include "core/sequence/lidar_timeline.h"

namespace s4d::pipeline {

GroundTruthMotion readGroundTruth(const std::filesystem::path& path) {
  const NpzReader npz(path);
  for (const char* key : {"poses", "trans", "betas"})
    if (!npz.contains(key)) throw FormatError(path.string(), std::string("no array '") + key + "'");
  const NpyArray poses = npz.read("poses"), trans = npz.read("trans"), betas = npz.read("betas");
  poses.expectShape({-1, 72});
  const auto n = static_cast<std::int64_t>(poses.dim(0));
  trans.expectShape({n, 3});
  betas.expectShape({10});
  poses.expectFinite();
  trans.expectFinite();
  betas.expectFinite();
  GroundTruthMotion g;
  g.file = path.string();
  SmplMotion& m = g.motion;
  const std::vector<double> p = poses.toDoubles(), t = trans.toDoubles(), b = betas.toDoubles();
  m.poses.resize(std::size_t(n));
  m.trans.resize(std::size_t(n));
  for (std::size_t k = 0; k < m.poses.size(); ++k) {
    std::copy_n(p.begin() + 72 * std::ptrdiff_t(k), 72, m.poses[k].begin());
    m.trans[k] = Eigen::Vector3d(t[3 * k], t[3 * k + 1], t[3 * k + 2]);
  }
  std::copy_n(b.begin(), 10, m.betas.begin());
  if (npz.contains("lidar_tstamps")) {
    const NpyArray stamps = npz.read("lidar_tstamps");
    stamps.expectShape({n});
    stamps.expectFinite();
    g.lidarTimes = stamps.toDoubles();
    if (!std::is_sorted(g.lidarTimes.begin(), g.lidarTimes.end()))
      throw FormatError(path.string(), "lidar_tstamps: not in time order");
  }
  return g;
}

std::filesystem::path groundTruthFile(const std::filesystem::path& sequence) {
  return sequence / "ground_truth" / "smpl_gt.npz";
}

std::vector<int> truthRowsAt(const GroundTruthMotion& truth, const std::vector<double>& times,
                             double tolerance) {
  std::vector<int> rows(times.size(), -1);
  const auto& stamps = truth.lidarTimes;
  if (stamps.empty()) {
    if (truth.motion.size() == times.size())
      for (std::size_t i = 0; i < rows.size(); ++i) rows[i] = int(i);
    return rows;
  }
  for (std::size_t i = 0; i < times.size(); ++i)
    rows[i] = nearestTimeWithin(stamps, times[i], tolerance);
  return rows;
}

std::optional<SmplMotion> truthAtTimes(const GroundTruthMotion& truth,
                                       const std::vector<double>& times, double tolerance,
                                       std::string* why) {
  const std::vector<int> rows = truthRowsAt(truth, times, tolerance);
  SmplMotion out;
  out.betas = truth.motion.betas;
  out.gender = truth.motion.gender;
  out.framerate = truth.motion.framerate;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i] < 0) {
      if (why)
        *why = truth.file + ": no true pose at t=" + std::to_string(times[i]) + " (frame " +
               std::to_string(i) + " of " + std::to_string(times.size()) + ")";
      return std::nullopt;
    }
    out.poses.push_back(truth.motion.poses[std::size_t(rows[i])]);
    out.trans.push_back(truth.motion.trans[std::size_t(rows[i])]);
  }
  return out;
}

std::optional<SmplMotion> truthOnFitFrames(const GroundTruthMotion& truth,
                                           const fit::FitInput& input, std::string* why) {
  std::vector<double> times;
  times.reserve(input.frames.size());
  for (const auto& f : input.frames) times.push_back(f.time);
  return truthAtTimes(truth, times, framePairingTolerance(medianFramePeriod(times)), why);
}

std::vector<std::int64_t> truthFrameIds(const GroundTruthMotion& truth,
                                        const LidarTimeline& lidar) {
  std::vector<std::int64_t> ids(truth.motion.size(), -1);
  if (lidar.size() == 0) {  // no LiDAR frames to pair with: row k is frame k
    for (std::size_t k = 0; k < ids.size(); ++k) ids[k] = std::int64_t(k);
    return ids;
  }
  // A gap keeps its row: the body there is as true as anywhere; only the points are missing.
  const std::vector<int> rows = truthRowsAt(truth, lidar.times, lidar.tolerance);
  for (std::size_t f = 0; f < rows.size(); ++f)
    if (rows[f] >= 0) ids[std::size_t(rows[f])] = std::int64_t(f);
  return ids;
}

}  // namespace s4d::pipeline
