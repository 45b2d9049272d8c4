#include "core/fit/icp_baseline.h"

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/base/error.h"
#include "core/body/lbs.h"
#include "core/eval/umeyama.h"
#include "core/fit/frame_geometry.h"

namespace s4d::fit {

FitResult icpBaseline(const FitInput& input, int first, int last, const FitOptions& options,
                      JobContext& job, const IcpOptions& icp) {
  options.check();
  const auto start = std::chrono::steady_clock::now();
  SubJobContext geomJob(job, 0.0, 0.5);
  const BodyGeometry g = computeBodyGeometry(input, first, last, options, geomJob);
  const int n = last - first + 1;
  FitResult r;
  r.first = first;
  r.last = last;
  r.poses.resize(n);
  r.trans.resize(n);
  r.frameDataRms.assign(n, std::nan(""));
  const double maxD2 = options.maxCorrespondence * options.maxCorrespondence;
  for (int i = 0; i < n; ++i) {
    job.throwIfCancelled();
    const FitFrame& f = input.frames[first + i];
    const FrameGeometry& fg = g.frames[i];
    r.poses[i] = f.imuPose;
    r.trans[i] = f.imuTrans;
    if (static_cast<int>(f.humanPoints.size()) < options.minHumanPoints ||
        fg.sampleOffsets.size() < 3)
      continue;
    // Samples in world (IMU pose); T moves them.
    std::vector<Eigen::Vector3d> world(fg.sampleOffsets.size());
    for (std::size_t k = 0; k < world.size(); ++k)
      world[k] = fg.sampleOffsets[k] + g.restPelvis + f.imuTrans;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    double rms = std::nan("");
    for (int it = 0; it < icp.iterations; ++it) {
      eval::PointRows src(f.humanPoints.size(), 3), dst(f.humanPoints.size(), 3);
      Eigen::Index m = 0;
      double sum = 0;
      for (const auto& y : f.humanPoints) {
        double best = std::numeric_limits<double>::infinity();
        Eigen::Vector3d bp;
        for (const auto& s : world) {
          const Eigen::Vector3d p = T * s;
          const double d2 = (p - y).squaredNorm();
          if (d2 < best) best = d2, bp = p;
        }
        if (best > maxD2) continue;
        src.row(m) = bp.transpose();
        dst.row(m) = y.transpose();
        sum += best;
        ++m;
      }
      if (m < 3) break;
      rms = std::sqrt(sum / m);
      eval::Similarity3 step;
      try {
        step = eval::umeyamaAlignment(src.topRows(m), dst.topRows(m), false);
      } catch (const InvalidArgument&) {
        break;  // degenerate points: keep what we have
      }
      Eigen::Isometry3d S = Eigen::Isometry3d::Identity();
      S.linear() = step.rotation;
      S.translation() = step.translation;
      T = S * T;
      if (step.translation.norm() + (step.rotation - Eigen::Matrix3d::Identity()).norm() <
          icp.convergence)
        break;
    }
    Eigen::Vector3d orient(f.imuPose[0], f.imuPose[1], f.imuPose[2]);
    Eigen::Vector3d trans = f.imuTrans;
    reframeRoot(T, g.restPelvis, orient, trans);
    for (int c = 0; c < 3; ++c) r.poses[i][c] = orient[c];
    r.trans[i] = trans;
    r.frameDataRms[i] = rms;
    job.reportProgress(0.5 + 0.5 * (i + 1) / n, "ICP baseline");
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace s4d::fit
