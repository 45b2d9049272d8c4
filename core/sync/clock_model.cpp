#include "core/sync/clock_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/base/error.h"

namespace s4d::sync {
namespace {

struct Centred {
  double meanS = 0, meanM = 0, sss = 0, ssm = 0, span = 0;
};
Centred centre(const std::vector<PeakPair>& p, std::size_t a, std::size_t b) {
  Centred c;
  const double n = static_cast<double>(b - a);
  for (std::size_t i = a; i < b; ++i) c.meanS += p[i].stream / n;
  // Master times are absolute (Unix seconds): subtract before squaring.
  const double m0 = p[a].master;
  for (std::size_t i = a; i < b; ++i) c.meanM += (p[i].master - m0) / n;
  for (std::size_t i = a; i < b; ++i) {
    const double ds = p[i].stream - c.meanS, dm = p[i].master - m0 - c.meanM;
    c.sss += ds * ds;
    c.ssm += ds * dm;
  }
  c.meanM += m0;
  c.span = p[b - 1].stream - p[a].stream;
  return c;
}

// Common drift of segments [bounds[k], bounds[k+1]) and their offsets.
std::vector<ClockModel> fitSegments(const std::vector<PeakPair>& p,
                                    const std::vector<std::size_t>& bounds,
                                    const ClockFitOptions& o, std::vector<std::string>* notes) {
  double sss = 0, ssm = 0, maxSpan = 0;
  std::vector<Centred> cs;
  for (std::size_t k = 0; k + 1 < bounds.size(); ++k) {
    cs.push_back(centre(p, bounds[k], bounds[k + 1]));
    sss += cs.back().sss;
    ssm += cs.back().ssm;
    maxSpan = std::max(maxSpan, cs.back().span);
  }
  double drift = 0;
  if (maxSpan >= o.minDriftSpan && sss > 0) {
    drift = ssm / sss - 1;
    if (std::abs(drift) > o.maxAbsDrift) {
      if (notes)
        notes->push_back("fitted drift " + std::to_string(drift * 1e6) +
                         " ppm exceeds the limit: clamped (mismatched peaks?)");
      drift = std::clamp(drift, -o.maxAbsDrift, o.maxAbsDrift);
    }
  } else if (notes) {
    notes->push_back(p.size() < 2 ? "one pair: offset only, drift 0"
                                  : "drift not fitted: the pairs span " + std::to_string(maxSpan) +
                                        " s (< " + std::to_string(o.minDriftSpan) + " s)");
  }
  std::vector<ClockModel> models;
  for (const Centred& c : cs) models.push_back({c.meanM - (1 + drift) * c.meanS, drift});
  return models;
}

}  // namespace

const ClockModel& PiecewiseClock::modelAtStream(double tStream) const {
  if (segments.empty()) throw InvalidArgument("PiecewiseClock: no segments");
  std::size_t k = 0;
  while (k + 1 < segments.size() && tStream >= segments[k + 1].streamStart) ++k;
  return segments[k].model;
}

double PiecewiseClock::toStream(double tMaster) const {
  if (segments.empty()) throw InvalidArgument("PiecewiseClock: no segments");
  for (std::size_t k = 0; k + 1 < segments.size(); ++k) {
    const double t = segments[k].model.toStream(tMaster);
    if (t < segments[k + 1].streamStart) return t;
  }
  return segments.back().model.toStream(tMaster);
}

double ClockFit::rms() const {
  double s = 0;
  for (const double r : residuals) s += r * r;
  return residuals.empty() ? 0 : std::sqrt(s / residuals.size());
}

ClockFit fitClock(std::vector<PeakPair> pairs, const ClockFitOptions& options) {
  if (pairs.empty()) throw InvalidArgument("fitClock: no matched peaks: cannot fit a clock model");
  for (const PeakPair& p : pairs)
    if (!std::isfinite(p.stream) || !std::isfinite(p.master))
      throw InvalidArgument("fitClock: a peak time is not finite");
  std::sort(pairs.begin(), pairs.end(),
            [](const PeakPair& a, const PeakPair& b) { return a.stream < b.stream; });
  for (std::size_t i = 1; i < pairs.size(); ++i)
    if (pairs[i].stream == pairs[i - 1].stream && pairs[i].master != pairs[i - 1].master)
      throw InvalidArgument("fitClock: two peaks at stream time " +
                            std::to_string(pairs[i].stream) + " map to different master times");

  // Greedy segmentation: pairs far off the model of their segment so far, all by about the
  // same amount, start a new one (a single far pair stays: an outlier shows as its residual).
  std::vector<std::size_t> bounds{0};
  const std::size_t need = static_cast<std::size_t>(std::max(1, options.minPairsAfterDrop));
  for (std::size_t i = 1; i < pairs.size() && options.detectFrameDrops; ++i) {
    const std::vector<std::size_t> cur{bounds.back(), i};
    const ClockModel m = fitSegments(pairs, cur, options, nullptr).front();
    auto miss = [&](std::size_t j) { return pairs[j].master - m.toMaster(pairs[j].stream); };
    auto limit = [&](std::size_t j) {
      return options.dropTolerance + options.maxAbsDrift * (pairs[j].stream - pairs[i - 1].stream);
    };
    if (std::abs(miss(i)) <= limit(i) || i + need > pairs.size()) continue;
    bool consistent = true;
    for (std::size_t j = i + 1; j < i + need && consistent; ++j)
      consistent = std::abs(miss(j)) > limit(j) && std::abs(miss(j) - miss(i)) <= limit(j);
    if (consistent) bounds.push_back(i);
  }
  bounds.push_back(pairs.size());

  ClockFit fit;
  const std::vector<ClockModel> models = fitSegments(pairs, bounds, options, &fit.notes);
  for (std::size_t k = 0; k < models.size(); ++k) {
    PiecewiseClock::Segment s;
    s.model = models[k];
    s.streamStart = k == 0 ? -std::numeric_limits<double>::infinity()
                           : 0.5 * (pairs[bounds[k] - 1].stream + pairs[bounds[k]].stream);
    fit.clock.segments.push_back(s);
    if (k > 0)
      fit.notes.push_back(
          "frame drop between stream times " + std::to_string(pairs[bounds[k] - 1].stream) +
          " and " + std::to_string(pairs[bounds[k]].stream) +
          " s: " + std::to_string(models[k].offset - models[k - 1].offset) + " s lost");
  }
  for (std::size_t k = 0; k + 1 < bounds.size(); ++k)
    for (std::size_t i = bounds[k]; i < bounds[k + 1]; ++i) {
      fit.residuals.push_back(pairs[i].master - models[k].toMaster(pairs[i].stream));
      fit.segmentOfPair.push_back(static_cast<int>(k));
    }
  return fit;
}

long nearestStreamFrame(const PiecewiseClock& clock, double tMaster, double rate, long frameCount) {
  if (!(rate > 0)) throw InvalidArgument("nearestStreamFrame: rate must be positive");
  const double k = std::round(clock.toStream(tMaster) * rate);
  if (!std::isfinite(k) || k < 0 || k >= static_cast<double>(frameCount)) return -1;
  return static_cast<long>(k);
}

}  // namespace s4d::sync
