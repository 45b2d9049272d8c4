#include "core/fit/points_init.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace s4d::fit {
namespace {

double median(std::vector<double> v) {
  const auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

// Centroid offset of one frame, or nothing when too little of the body is seen.
std::optional<Eigen::Vector2d> frameOffset(const FitFrame& f, const FrameGeometry& fg,
                                           const Eigen::Vector3d& origin,
                                           const PointsInitOptions& o) {
  if (static_cast<int>(f.humanPoints.size()) < o.minPoints || fg.sampleOffsets.empty())
    return std::nullopt;
  double zLo = std::numeric_limits<double>::infinity(), zHi = -zLo;
  Eigen::Vector2d points = Eigen::Vector2d::Zero();
  for (const auto& p : f.humanPoints) {
    zLo = std::min(zLo, p.z()), zHi = std::max(zHi, p.z());
    points += p.head<2>();
  }
  points /= static_cast<double>(f.humanPoints.size());
  zLo -= o.bandMargin, zHi += o.bandMargin;
  Eigen::Vector2d samples = Eigen::Vector2d::Zero();
  int inBand = 0;
  for (const auto& a : fg.sampleOffsets) {
    const Eigen::Vector3d s = a + origin;
    if (s.z() < zLo || s.z() > zHi) continue;
    samples += s.head<2>();
    ++inBand;
  }
  if (inBand < o.minPoints) return std::nullopt;
  const Eigen::Vector2d d = points - samples / inBand;
  if (!(d.norm() <= o.maxOffset)) return std::nullopt;
  return d;
}

}  // namespace

std::vector<Eigen::Vector3d> pointsInitOffsets(const FitInput& input, const BodyGeometry& g,
                                               int first, const PointsInitOptions& options) {
  const int n = static_cast<int>(g.frames.size());
  std::vector<std::optional<Eigen::Vector2d>> measured(n);
  for (int i = 0; i < n; ++i) {
    const FitFrame& f = input.frames[first + i];
    measured[i] = frameOffset(f, g.frames[i], g.restPelvis + f.imuTrans, options);
  }
  std::vector<Eigen::Vector3d> out(n, Eigen::Vector3d::Zero());
  std::vector<int> have;
  for (int i = 0; i < n; ++i)
    if (measured[i]) have.push_back(i);
  if (have.empty()) return out;
  std::vector<double> xs, ys;
  for (int i = 0; i < n; ++i) {
    xs.clear(), ys.clear();
    for (int k = std::max(0, i - options.window); k <= std::min(n - 1, i + options.window); ++k)
      if (measured[k]) xs.push_back(measured[k]->x()), ys.push_back(measured[k]->y());
    if (xs.empty()) {  // the nearest measured frame
      const auto it = std::lower_bound(have.begin(), have.end(), i);
      int k = it == have.end() ? have.back() : *it;
      if (it != have.begin() && (it == have.end() || i - *(it - 1) < *it - i)) k = *(it - 1);
      out[i] = Eigen::Vector3d(measured[k]->x(), measured[k]->y(), 0);
      continue;
    }
    out[i] = Eigen::Vector3d(median(xs), median(ys), 0);
  }
  return out;
}

}  // namespace s4d::fit
