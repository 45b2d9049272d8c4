#include "core/sync/peak_detection.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Dense>

#include "core/base/error.h"

namespace s4d::sync {

std::vector<SignalPeak> findPeaks(const std::vector<double>& times,
                                  const std::vector<double>& values,
                                  const PeakFindOptions& options) {
  if (times.size() != values.size())
    throw InvalidArgument("findPeaks: " + std::to_string(times.size()) + " times but " +
                          std::to_string(values.size()) + " values");
  // Work on the finite samples only: a gap neither makes nor breaks a peak.
  std::vector<std::size_t> idx;
  idx.reserve(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(times[i]))
      throw InvalidArgument("findPeaks: time " + std::to_string(i) + " is not finite");
    if (i > 0 && !(times[i] > times[i - 1]))
      throw InvalidArgument("findPeaks: times do not increase at sample " + std::to_string(i));
    if (std::isfinite(values[i])) idx.push_back(i);
  }
  const std::size_t n = idx.size();
  auto v = [&](std::size_t k) { return values[idx[k]]; };
  std::vector<SignalPeak> peaks;
  std::size_t k = 1;
  while (k + 1 < n) {
    if (!(v(k) > v(k - 1))) {
      ++k;
      continue;
    }
    std::size_t end = k;  // plateau [k, end]
    while (end + 1 < n && v(end + 1) == v(k)) ++end;
    if (end + 1 < n && v(end + 1) < v(k)) {
      const std::size_t mid = (k + end) / 2;
      const double h = v(k);
      double leftMin = h, rightMin = h;
      for (std::size_t j = k; j-- > 0;) {
        if (v(j) > h) break;
        leftMin = std::min(leftMin, v(j));
      }
      for (std::size_t j = end + 1; j < n; ++j) {
        if (v(j) > h) break;
        rightMin = std::min(rightMin, v(j));
      }
      const double prominence = h - std::max(leftMin, rightMin);
      if (prominence >= options.minProminence)
        peaks.push_back({idx[mid], times[idx[mid]], h, prominence});
    }
    k = end + 1;
  }
  if (options.minSeparation > 0 && peaks.size() > 1) {
    std::vector<std::size_t> order(peaks.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return peaks[a].value > peaks[b].value; });
    std::vector<bool> keep(peaks.size(), true);
    for (std::size_t a = 0; a < order.size(); ++a) {
      if (!keep[order[a]]) continue;
      for (std::size_t b = a + 1; b < order.size(); ++b)
        if (std::abs(peaks[order[b]].time - peaks[order[a]].time) < options.minSeparation)
          keep[order[b]] = false;
    }
    std::vector<SignalPeak> kept;
    for (std::size_t i = 0; i < peaks.size(); ++i)
      if (keep[i]) kept.push_back(peaks[i]);
    peaks.swap(kept);
  }
  return peaks;
}

double refinePeakTime(const std::vector<double>& times, const std::vector<double>& values,
                      std::size_t index, const PeakRefineOptions& options) {
  if (times.size() != values.size() || index >= times.size())
    throw InvalidArgument("refinePeakTime: index or lengths out of range");
  const double t0 = times[index];
  std::vector<std::size_t> use;
  for (std::size_t i = index; i-- > 0 && t0 - times[i] <= options.halfWindow;)
    if (std::isfinite(values[i])) use.push_back(i);
  for (std::size_t i = index; i < times.size() && times[i] - t0 <= options.halfWindow; ++i)
    if (std::isfinite(values[i])) use.push_back(i);
  if (use.size() < 3) {
    use.clear();
    for (std::size_t i = index; i-- > 0;)
      if (std::isfinite(values[i])) {
        use.push_back(i);
        break;
      }
    if (std::isfinite(values[index])) use.push_back(index);
    for (std::size_t i = index + 1; i < times.size(); ++i)
      if (std::isfinite(values[i])) {
        use.push_back(i);
        break;
      }
    if (use.size() < 3) return t0;
  }
  // Centre the times on the peak sample: conditioning with absolute (Unix) times.
  double tp = t0;
  if (options.knownCurvature > 0) {
    // y + c/2 x^2 = a + b x with b = c * (tp - t0): a straight line.
    Eigen::MatrixXd A(use.size(), 2);
    Eigen::VectorXd y(use.size());
    for (std::size_t r = 0; r < use.size(); ++r) {
      const double x = times[use[r]] - t0;
      A(r, 0) = 1;
      A(r, 1) = x;
      y(r) = values[use[r]] + 0.5 * options.knownCurvature * x * x;
    }
    const Eigen::Vector2d c = A.colPivHouseholderQr().solve(y);
    tp = t0 + c(1) / options.knownCurvature;
  } else {
    Eigen::MatrixXd A(use.size(), 3);
    Eigen::VectorXd y(use.size());
    for (std::size_t r = 0; r < use.size(); ++r) {
      const double x = times[use[r]] - t0;
      A(r, 0) = 1;
      A(r, 1) = x;
      A(r, 2) = x * x;
      y(r) = values[use[r]];
    }
    const Eigen::Vector3d c = A.colPivHouseholderQr().solve(y);
    if (!(c(2) < 0)) return t0;
    tp = t0 - c(1) / (2 * c(2));
  }
  double lo = t0, hi = t0;
  for (const std::size_t i : use) {
    lo = std::min(lo, times[i]);
    hi = std::max(hi, times[i]);
  }
  if (!std::isfinite(tp) || tp < lo || tp > hi) return t0;
  return tp;
}

double refineFlightApex(const std::vector<double>& times, const std::vector<double>& values,
                        double guess, const FlightApexOptions& options) {
  if (times.size() != values.size())
    throw InvalidArgument("refineFlightApex: " + std::to_string(times.size()) + " times but " +
                          std::to_string(values.size()) + " values");
  if (!(options.curvature > 0) || !(options.halfWindow > 0))
    throw InvalidArgument("refineFlightApex: curvature and halfWindow must be positive");
  double tp = guess;
  for (int it = 0; it < std::max(1, options.iterations); ++it) {
    const auto first = std::lower_bound(times.begin(), times.end(), tp - options.halfWindow);
    // Sums for the line y + c/2 x^2 = a + b x, x centred on the estimate.
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (auto t = first; t != times.end() && *t <= tp + options.halfWindow; ++t) {
      const double v = values[static_cast<std::size_t>(t - times.begin())];
      if (!std::isfinite(v)) continue;
      const double x = *t - tp, y = v + 0.5 * options.curvature * x * x;
      n += 1;
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
    }
    const double det = n * sxx - sx * sx;
    if (n < options.minSamples || !(det > 0)) return guess;
    const double b = (n * sxy - sx * sy) / det;
    const double step = b / options.curvature;
    if (!std::isfinite(step) || std::abs(step) > options.halfWindow) return guess;
    tp += step;
    if (std::abs(step) < 1e-7) break;
  }
  return tp;
}

namespace {

// One known-curvature fit of tracks sharing the apex, the window re-centred (see
// refineFlightApexTracks). Returns NaN when it cannot fit.
double fitSharedApex(const std::vector<double>& times,
                     const std::vector<std::vector<double>>& tracks, double guess,
                     const FlightApexOptions& options) {
  double tp = guess;
  for (int it = 0; it < std::max(1, options.iterations); ++it) {
    const auto first = static_cast<std::size_t>(
        std::lower_bound(times.begin(), times.end(), tp - options.halfWindow) - times.begin());
    std::size_t end = first;
    while (end < times.size() && times[end] <= tp + options.halfWindow) ++end;
    int frames = 0;
    for (std::size_t i = first; i < end; ++i) {
      bool any = false;
      for (const std::vector<double>& track : tracks) any = any || std::isfinite(track[i]);
      frames += any ? 1 : 0;
    }
    // Slope of y + c/2 x^2 against x, each track about its own mean (its own height).
    double sxyAll = 0, sxxAll = 0;
    for (const std::vector<double>& track : tracks) {
      double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
      for (std::size_t i = first; i < end; ++i) {
        if (!std::isfinite(track[i])) continue;
        const double x = times[i] - tp, y = track[i] + 0.5 * options.curvature * x * x;
        n += 1;
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
      }
      if (n < 2) continue;
      sxyAll += sxy - sx * sy / n;
      sxxAll += sxx - sx * sx / n;
    }
    if (frames < options.minSamples || !(sxxAll > 0)) return std::nan("");
    const double step = sxyAll / sxxAll / options.curvature;
    if (!std::isfinite(step) || std::abs(step) > options.halfWindow) return std::nan("");
    tp += step;
    if (std::abs(step) < 1e-7) break;
  }
  return tp;
}

// The frame in the window about `tp` whose mean residual (over its tracks, each about its
// own height) is the largest beyond the outlier bound, or npos.
std::size_t worstOutlier(const std::vector<double>& times,
                         const std::vector<std::vector<double>>& tracks, double tp,
                         const FlightApexOptions& o) {
  const auto first = static_cast<std::size_t>(
      std::lower_bound(times.begin(), times.end(), tp - o.halfWindow) - times.begin());
  std::size_t end = first;
  while (end < times.size() && times[end] <= tp + o.halfWindow) ++end;
  const auto lifted = [&](const std::vector<double>& track, std::size_t i) {
    const double x = times[i] - tp;
    return track[i] + 0.5 * o.curvature * x * x;
  };
  std::vector<double> sum(end - first, 0.0), count(end - first, 0.0);
  for (const std::vector<double>& track : tracks) {
    double n = 0, mean = 0;
    for (std::size_t i = first; i < end; ++i)
      if (std::isfinite(track[i])) {
        mean += lifted(track, i);
        n += 1;
      }
    if (n < 2) continue;
    mean /= n;
    for (std::size_t i = first; i < end; ++i)
      if (std::isfinite(track[i])) {
        sum[i - first] += lifted(track, i) - mean;
        count[i - first] += 1;
      }
  }
  std::vector<double> residuals, magnitudes;
  for (std::size_t k = 0; k < sum.size(); ++k)
    if (count[k] > 0) residuals.push_back(sum[k] / count[k]);
  if (residuals.size() < 5) return std::string::npos;
  // Residuals about their median (the heights are fitted per track, at the estimate's slope 0).
  std::vector<double> sorted = residuals;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  for (const double r : residuals) magnitudes.push_back(std::abs(r - median));
  sorted = magnitudes;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double bound = std::max(o.minOutlier, o.outlierSigmas * 1.4826 * sorted[sorted.size() / 2]);
  std::size_t worst = std::string::npos;
  double worstMagnitude = bound;
  for (std::size_t k = 0, m = 0; k < sum.size(); ++k) {
    if (count[k] == 0) continue;
    if (magnitudes[m] > worstMagnitude) {
      worstMagnitude = magnitudes[m];
      worst = first + k;
    }
    ++m;
  }
  return worst;
}

}  // namespace

double refineFlightApexTracks(const std::vector<double>& times,
                              const std::vector<std::vector<double>>& tracks, double guess,
                              const FlightApexOptions& options) {
  for (const std::vector<double>& track : tracks)
    if (track.size() != times.size())
      throw InvalidArgument("refineFlightApexTracks: " + std::to_string(times.size()) +
                            " times but a track of " + std::to_string(track.size()));
  if (!(options.curvature > 0) || !(options.halfWindow > 0))
    throw InvalidArgument("refineFlightApexTracks: curvature and halfWindow must be positive");
  double tp = fitSharedApex(times, tracks, guess, options);
  if (!std::isfinite(tp)) return guess;
  if (options.maxOutliers <= 0) return tp;
  std::vector<std::vector<double>> kept;  // copied only when a frame is dropped
  for (int round = 0; round < options.maxOutliers; ++round) {
    const std::vector<std::vector<double>>& current = kept.empty() ? tracks : kept;
    const std::size_t worst = worstOutlier(times, current, tp, options);
    if (worst == std::string::npos) break;
    if (kept.empty()) kept = tracks;
    for (std::vector<double>& track : kept) track[worst] = std::nan("");
    const double refit = fitSharedApex(times, kept, tp, options);
    if (!std::isfinite(refit)) break;
    tp = refit;
  }
  return tp;
}

}  // namespace s4d::sync
