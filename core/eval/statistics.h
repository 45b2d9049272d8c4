#pragma once
// Summary statistics of an error vector, as the `evo` package reports them:
// rmse, mean, median, std (population, numpy's default ddof = 0), min, max and sse.

#include <cstddef>
#include <span>

namespace s4d::eval {

struct ErrorStatistics {
  double rmse = 0;
  double mean = 0;
  double median = 0;  // mean of the two middle values for an even count (numpy.median)
  double std = 0;     // population standard deviation
  double min = 0;
  double max = 0;
  double sse = 0;  // sum of squared errors
  std::size_t count = 0;
};

// Throws InvalidArgument for an empty vector or a NaN/Inf error.
ErrorStatistics computeStatistics(std::span<const double> errors);

}  // namespace s4d::eval
