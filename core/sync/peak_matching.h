#pragma once
// Matching the jump peaks of a stream to those of the master clock when the counts differ
// or the first jumps are missing: the alignment whose shift maps the most stream peaks onto
// master peaks (the pattern of jump intervals), ties broken by the smallest residuals.

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/sync/clock_model.h"

namespace s4d::sync {

struct PeakMatchOptions {
  double tolerance = 0.06;  // seconds between a shifted stream peak and its master peak
  // Search shifts only within [minShift, maxShift] (master - stream, seconds); the default
  // allows any.
  double minShift = -1e300, maxShift = 1e300;
  // The master recording's time range: among alignments matching as many peaks, the one
  // mapping fewer stream peaks outside it wins (all sensors record the jumps). NaN = unknown.
  double masterStart = std::numeric_limits<double>::quiet_NaN();
  double masterEnd = std::numeric_limits<double>::quiet_NaN();
  // Frame drops: stream peaks left unmatched before or after the best alignment may match at
  // another shift differing by up to this many seconds (0 = off), when at least
  // minPairsAfterDrop of them do (one stray peak is no evidence of a drop).
  double maxDropShift = 2.0;
  int minPairsAfterDrop = 2;
};

struct PeakMatch {
  std::vector<PeakPair> pairs;                               // in time order
  std::vector<std::pair<std::size_t, std::size_t>> indices;  // (stream, master) peak indices
  double shift = 0;                                          // mean master - stream of the pairs
  bool ambiguous = false;  // another alignment matched as many peaks
  std::string message;     // why nothing matched, or what is ambiguous
};

// One-to-one, order-keeping. Empty `pairs` (with a message) when either list is empty.
PeakMatch matchPeaks(const std::vector<double>& streamPeaks, const std::vector<double>& masterPeaks,
                     const PeakMatchOptions& options = {});

}  // namespace s4d::sync
