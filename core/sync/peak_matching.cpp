#include "core/sync/peak_matching.h"

#include <algorithm>
#include <cmath>

namespace s4d::sync {
namespace {

struct Alignment {
  std::vector<std::pair<std::size_t, std::size_t>> indices;
  double cost = 0;  // sum of squared residuals about the mean shift
  double shift = 0;
  int outside = 0;  // stream peaks mapped outside the master's range
};

Alignment align(const std::vector<double>& s, const std::vector<double>& m, double shift,
                double tol) {
  Alignment a;
  std::size_t j = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double want = s[i] + shift;
    while (j < m.size() && m[j] < want - tol) ++j;
    if (j < m.size() && std::abs(m[j] - want) <= tol) {
      // The nearer of this and the next master peak, keeping order.
      std::size_t best = j;
      if (j + 1 < m.size() && std::abs(m[j + 1] - want) < std::abs(m[j] - want)) best = j + 1;
      a.indices.push_back({i, best});
      j = best + 1;
    }
  }
  double mean = 0;
  for (const auto& [i, k] : a.indices) mean += (m[k] - s[i]) / a.indices.size();
  for (const auto& [i, k] : a.indices) a.cost += std::pow(m[k] - s[i] - mean, 2);
  a.shift = mean;
  return a;
}

// The alignment of s[s0, s1) with m[m0, m1) (indices into the whole lists) matching the most
// peaks at a shift that differs from `around` by more than the tolerance and at most
// maxDropShift; empty when fewer than minPairsAfterDrop match.
Alignment dropAlignment(const std::vector<double>& s, const std::vector<double>& m, std::size_t s0,
                        std::size_t s1, std::size_t m0, std::size_t m1, double around,
                        const PeakMatchOptions& o) {
  Alignment best;
  if (s0 >= s1 || m0 >= m1) return best;
  const std::vector<double> ss(s.begin() + s0, s.begin() + s1), mm(m.begin() + m0, m.begin() + m1);
  for (const double si : ss)
    for (const double mj : mm) {
      const double d = std::abs(mj - si - around);
      if (d <= o.tolerance || d > o.maxDropShift) continue;
      Alignment a = align(ss, mm, mj - si, o.tolerance);
      if (a.indices.size() > best.indices.size() ||
          (a.indices.size() == best.indices.size() && a.cost < best.cost))
        best = std::move(a);
    }
  if (static_cast<int>(best.indices.size()) < std::max(1, o.minPairsAfterDrop)) return {};
  for (auto& [i, k] : best.indices) {
    i += s0;
    k += m0;
  }
  return best;
}

// Adds the groups of peaks that match at other shifts after and before the matched ones.
bool extendAcrossDrops(const std::vector<double>& s, const std::vector<double>& m, Alignment& best,
                       const PeakMatchOptions& o) {
  if (!(o.maxDropShift > 0) || best.indices.empty()) return false;
  bool extended = false;
  for (double shift = best.shift;;) {  // after the last matched pair
    const auto [ls, lm] = best.indices.back();
    const Alignment a = dropAlignment(s, m, ls + 1, s.size(), lm + 1, m.size(), shift, o);
    if (a.indices.empty()) break;
    best.indices.insert(best.indices.end(), a.indices.begin(), a.indices.end());
    shift = a.shift;
    extended = true;
  }
  for (double shift = best.shift;;) {  // before the first one
    const auto [fs, fm] = best.indices.front();
    const Alignment a = dropAlignment(s, m, 0, fs, 0, fm, shift, o);
    if (a.indices.empty()) break;
    best.indices.insert(best.indices.begin(), a.indices.begin(), a.indices.end());
    shift = a.shift;
    extended = true;
  }
  return extended;
}

}  // namespace

PeakMatch matchPeaks(const std::vector<double>& streamPeaksIn,
                     const std::vector<double>& masterPeaksIn, const PeakMatchOptions& options) {
  PeakMatch out;
  if (streamPeaksIn.empty() || masterPeaksIn.empty()) {
    out.message = streamPeaksIn.empty() ? "no peaks in the stream" : "no peaks on the master clock";
    return out;
  }
  std::vector<double> s = streamPeaksIn, m = masterPeaksIn;
  std::sort(s.begin(), s.end());
  std::sort(m.begin(), m.end());
  // Every (stream, master) pair proposes a shift; keep the one matching the most peaks.
  std::vector<Alignment> all;
  for (const double si : s)
    for (const double mj : m) {
      const double shift = mj - si;
      if (shift < options.minShift || shift > options.maxShift) continue;
      Alignment a = align(s, m, shift, options.tolerance);
      if (std::isfinite(options.masterStart) && std::isfinite(options.masterEnd))
        for (const double t : s)
          if (t + a.shift < options.masterStart || t + a.shift > options.masterEnd) ++a.outside;
      all.push_back(std::move(a));
    }
  Alignment best;
  for (const Alignment& a : all)
    if (best.indices.empty() || a.indices.size() > best.indices.size() ||
        (a.indices.size() == best.indices.size() &&
         (a.outside < best.outside || (a.outside == best.outside && a.cost < best.cost))))
      best = a;
  bool ties = false;
  for (const Alignment& a : all)
    if (a.indices.size() == best.indices.size() && a.outside == best.outside &&
        a.indices != best.indices)
      ties = true;
  if (best.indices.empty()) {
    out.message = "no alignment of the stream peaks falls within the allowed shift";
    return out;
  }
  const std::size_t firstGroup = best.indices.size();
  const bool dropped = extendAcrossDrops(s, m, best, options);
  out.indices = best.indices;
  out.shift = best.shift;
  for (const auto& [i, k] : best.indices) out.pairs.push_back({s[i], m[k]});
  if (dropped) {
    out.message = std::to_string(best.indices.size() - firstGroup) +
                  " peaks match at another shift: the stream dropped frames (a piecewise clock)";
  } else if (ties && s.size() > 1 && m.size() > 1) {
    out.ambiguous = true;
    out.message = "another alignment matches " + std::to_string(best.indices.size()) +
                  " peaks too: confirm the pairs (the one with the smallest residuals is kept)";
  }
  return out;
}

}  // namespace s4d::sync
