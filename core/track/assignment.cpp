#include "core/track/assignment.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/base/error.h"

namespace s4d::track {

const std::vector<int>& AssignmentSolver::solve(const std::vector<double>& costs, int rows,
                                                int cols) {
  if (rows < 0 || cols < 0 || costs.size() != static_cast<std::size_t>(rows) * cols) {
    throw InvalidArgument("solveAssignment: " + std::to_string(costs.size()) + " costs for a " +
                          std::to_string(rows) + " x " + std::to_string(cols) + " matrix");
  }
  result_.assign(rows, -1);
  if (rows == 0 || cols == 0) return result_;

  // Work on n <= m: transpose when there are more rows than columns.
  const bool transposed = rows > cols;
  const int n = transposed ? cols : rows;
  const int m = transposed ? rows : cols;
  square_.resize(static_cast<std::size_t>(n) * m);
  double maxAbs = 0;
  bool anyAllowed = false;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double x = costs[static_cast<std::size_t>(r) * cols + c];
      if (std::isfinite(x)) {
        maxAbs = std::max(maxAbs, std::abs(x));
        anyAllowed = true;
      }
    }
  }
  if (!anyAllowed) return result_;
  // A forbidden edge costs more than any set of allowed ones could gain by avoiding it.
  const double large = 2.0 * n * (maxAbs + 1.0) + 1.0;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double x = costs[static_cast<std::size_t>(r) * cols + c];
      const std::size_t at =
          transposed ? static_cast<std::size_t>(c) * m + r : static_cast<std::size_t>(r) * m + c;
      square_[at] = std::isfinite(x) ? x : large;
    }
  }

  // Potentials u (rows 1..n), v (cols 0..m); column 0 is the virtual start of each path.
  const double inf = std::numeric_limits<double>::infinity();
  u_.assign(n + 1, 0.0);
  v_.assign(m + 1, 0.0);
  rowOfCol_.assign(m + 1, 0);
  way_.assign(m + 1, 0);
  for (int i = 1; i <= n; ++i) {
    rowOfCol_[0] = i;
    int col0 = 0;
    minTo_.assign(m + 1, inf);
    used_.assign(m + 1, 0);
    do {
      used_[col0] = 1;
      const int row = rowOfCol_[col0];
      double delta = inf;
      int col1 = 0;
      const double* rowCosts = &square_[static_cast<std::size_t>(row - 1) * m];
      for (int j = 1; j <= m; ++j) {
        if (used_[j]) continue;
        const double reduced = rowCosts[j - 1] - u_[row] - v_[j];
        if (reduced < minTo_[j]) {
          minTo_[j] = reduced;
          way_[j] = col0;
        }
        if (minTo_[j] < delta) {
          delta = minTo_[j];
          col1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used_[j]) {
          u_[rowOfCol_[j]] += delta;
          v_[j] -= delta;
        } else {
          minTo_[j] -= delta;
        }
      }
      col0 = col1;
    } while (rowOfCol_[col0] != 0);
    // Flip the augmenting path.
    do {
      const int prev = way_[col0];
      rowOfCol_[col0] = rowOfCol_[prev];
      col0 = prev;
    } while (col0 != 0);
  }

  for (int j = 1; j <= m; ++j) {
    const int i = rowOfCol_[j];
    if (i == 0) continue;
    const int r = transposed ? j - 1 : i - 1;
    const int c = transposed ? i - 1 : j - 1;
    if (std::isfinite(costs[static_cast<std::size_t>(r) * cols + c])) result_[r] = c;
  }
  return result_;
}

std::vector<int> solveAssignment(const std::vector<double>& costs, int rows, int cols) {
  AssignmentSolver solver;
  return solver.solve(costs, rows, cols);
}

}  // namespace s4d::track
