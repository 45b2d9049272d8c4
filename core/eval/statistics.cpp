#include "core/eval/statistics.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/base/error.h"

namespace s4d::eval {

ErrorStatistics computeStatistics(std::span<const double> errors) {
  if (errors.empty()) throw InvalidArgument("error statistics: no errors to summarize");
  ErrorStatistics s;
  s.count = errors.size();
  s.min = errors[0];
  s.max = errors[0];
  double sum = 0;
  for (const double e : errors) {
    if (!std::isfinite(e)) throw InvalidArgument("error statistics: an error is NaN or infinite");
    sum += e;
    s.sse += e * e;
    s.min = std::min(s.min, e);
    s.max = std::max(s.max, e);
  }
  const double n = static_cast<double>(s.count);
  s.mean = sum / n;
  s.rmse = std::sqrt(s.sse / n);
  // Two-pass variance: accurate when the errors sit far from zero.
  double squaredDeviation = 0;
  for (const double e : errors) squaredDeviation += (e - s.mean) * (e - s.mean);
  s.std = std::sqrt(squaredDeviation / n);

  std::vector<double> sorted(errors.begin(), errors.end());
  const std::size_t mid = sorted.size() / 2;
  std::nth_element(sorted.begin(), sorted.begin() + mid, sorted.end());
  const double upper = sorted[mid];
  if (sorted.size() % 2 == 1) {
    s.median = upper;
  } else {
    const double lower = *std::max_element(sorted.begin(), sorted.begin() + mid);
    s.median = 0.5 * (lower + upper);
  }
  return s;
}

}  // namespace s4d::eval
