#include "core/sync/waveform_alignment.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace s4d::sync {
namespace {

// Linear interpolation of the template at t; NaN outside it or next to a gap.
double sampleAt(const Waveform& w, double t) {
  const auto it = std::upper_bound(w.times.begin(), w.times.end(), t);
  if (it == w.times.begin() || it == w.times.end()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t i = static_cast<std::size_t>(it - w.times.begin());
  const double t0 = w.times[i - 1], t1 = w.times[i];
  const double u = t1 > t0 ? (t - t0) / (t1 - t0) : 0;
  return w.values[i - 1] + u * (w.values[i] - w.values[i - 1]);
}

struct Fit {
  double cost = std::numeric_limits<double>::infinity();  // mean squared residual
  double scale = 0;
  double explained = 0;  // R^2
  int samples = 0;
};

// Least squares of signal = a + s * template(t - shift) over the window.
Fit fitAt(const Waveform& templ, double center, const Waveform& stream, double shift,
          const WaveformAlignOptions& o) {
  const double lo = center + shift - o.halfWindow, hi = center + shift + o.halfWindow;
  auto first = std::lower_bound(stream.times.begin(), stream.times.end(), lo);
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (auto it = first; it != stream.times.end() && *it <= hi; ++it) {
    const double y = stream.values[static_cast<std::size_t>(it - stream.times.begin())];
    const double x = sampleAt(templ, *it - shift);
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    syy += y * y;
  }
  Fit f;
  f.samples = static_cast<int>(n);
  if (f.samples < o.minSamples) return f;
  const double vx = sxx - sx * sx / n, cxy = sxy - sx * sy / n, vy = syy - sy * sy / n;
  if (!(vx > 0)) return f;
  f.scale = cxy / vx;
  f.cost = std::max(0.0, vy - cxy * cxy / vx) / n;
  f.explained = vy > 0 ? cxy * cxy / vx / vy : 0;
  return f;
}

}  // namespace

WaveformAlignment alignToTemplate(const Waveform& templ, double center, const Waveform& stream,
                                  double guess, const WaveformAlignOptions& o) {
  WaveformAlignment out;
  const double shift0 = guess - center;
  const int steps = static_cast<int>(std::ceil(o.searchRadius / o.step));
  std::vector<Fit> fits(2 * steps + 1);
  int best = -1;
  for (int k = -steps; k <= steps; ++k) {
    Fit& f = fits[k + steps] = fitAt(templ, center, stream, shift0 + k * o.step, o);
    if (f.scale > 0 && (best < 0 || f.cost < fits[best].cost)) best = k + steps;
  }
  if (best < 0 || !std::isfinite(fits[best].cost)) return out;
  // Parabola through the best shift and its neighbours for the sub-step minimum.
  double offset = 0;
  if (best > 0 && best < 2 * steps) {
    const double c0 = fits[best - 1].cost, c1 = fits[best].cost, c2 = fits[best + 1].cost;
    const double denom = c0 - 2 * c1 + c2;
    if (std::isfinite(c0) && std::isfinite(c2) && denom > 0)
      offset = std::clamp(0.5 * (c0 - c2) / denom, -0.5, 0.5);
  }
  const double shift = shift0 + (best - steps + offset) * o.step;
  const Fit f = fitAt(templ, center, stream, shift, o);
  if (!(f.scale > 0) || !std::isfinite(f.cost) || f.explained < o.minExplained) return out;
  out.valid = true;
  out.time = center + shift;
  out.rms = std::sqrt(f.cost);
  out.scale = f.scale;
  out.samples = f.samples;
  return out;
}

}  // namespace s4d::sync
