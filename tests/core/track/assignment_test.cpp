// The assignment solver against brute force: most allowed pairs first, then least cost.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "core/base/error.h"
#include "core/track/assignment.h"

namespace s4d::track {
namespace {

// Best (pairs, cost) over all injective maps of the smaller side, by enumeration.
std::pair<int, double> bruteForce(const std::vector<double>& c, int rows, int cols) {
  std::pair<int, double> best{-1, 0};
  const bool t = rows > cols;
  const int n = t ? cols : rows, m = t ? rows : cols;
  std::vector<int> perm(m);
  std::iota(perm.begin(), perm.end(), 0);
  do {
    int pairs = 0;
    double cost = 0;
    for (int i = 0; i < n; ++i) {
      const double x = t ? c[perm[i] * cols + i] : c[i * cols + perm[i]];
      if (std::isfinite(x)) {
        ++pairs;
        cost += x;
      }
    }
    if (pairs > best.first || (pairs == best.first && cost < best.second - 1e-12))
      best = {pairs, cost};
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

TEST(Assignment, ClassicThreeByThree) {
  // Optimal: (0,1), (1,0), (2,2) with cost 1 + 2 + 2 = 5.
  const std::vector<double> c = {4, 1, 3, 2, 0, 5, 3, 2, 2};
  const auto a = solveAssignment(c, 3, 3);
  EXPECT_EQ(a, (std::vector<int>{1, 0, 2}));
}

TEST(Assignment, RectangularAndForbidden) {
  // Row 1 may only take column 0, so row 0 must leave it even though it is its cheapest.
  const std::vector<double> c = {0.1, 0.9, kForbidden, 0.5, kForbidden, kForbidden};
  EXPECT_EQ(solveAssignment(c, 2, 3), (std::vector<int>{1, 0}));
  // Transposed (3 rows, 2 columns).
  const std::vector<double> t = {0.1, 0.5, 0.9, kForbidden, kForbidden, kForbidden};
  EXPECT_EQ(solveAssignment(t, 3, 2), (std::vector<int>{1, 0, -1}));
  // All forbidden, NaN counts as forbidden.
  EXPECT_EQ(solveAssignment({kForbidden, std::nan("")}, 1, 2), (std::vector<int>{-1}));
  EXPECT_TRUE(solveAssignment({}, 0, 4).empty());
  EXPECT_EQ(solveAssignment({}, 2, 0), (std::vector<int>{-1, -1}));
  EXPECT_THROW(solveAssignment({1, 2, 3}, 2, 2), InvalidArgument);
}

TEST(Assignment, MatchesBruteForceOnRandomMatrices) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  AssignmentSolver solver;
  for (int trial = 0; trial < 400; ++trial) {
    const int rows = 1 + int(rng() % 6), cols = 1 + int(rng() % 6);
    std::vector<double> c(rows * cols);
    for (double& x : c) x = u(rng) < 0.3 ? kForbidden : std::round(u(rng) * 20) / 4;
    const auto& a = solver.solve(c, rows, cols);
    int pairs = 0;
    double cost = 0;
    std::vector<int> used(cols, 0);
    for (int r = 0; r < rows; ++r) {
      if (a[r] < 0) continue;
      ASSERT_TRUE(std::isfinite(c[r * cols + a[r]]));
      ASSERT_EQ(used[a[r]]++, 0);
      ++pairs;
      cost += c[r * cols + a[r]];
    }
    const auto best = bruteForce(c, rows, cols);
    ASSERT_EQ(pairs, best.first) << "trial " << trial;
    ASSERT_NEAR(cost, best.second, 1e-9) << "trial " << trial;
  }
}

}  // namespace
}  // namespace s4d::track
