#pragma once
// Minimum-cost rectangular assignment (Hungarian method with potentials, shortest augmenting
// paths: O(n^2 m) for n <= m). Forbidden pairs are +inf (or NaN): the solver first maximises
// the number of allowed pairs, then minimises their total cost, as scipy's
// linear_sum_assignment does after py-motmetrics replaces forbidden edges by a large cost.

#include <limits>
#include <vector>

namespace s4d::track {

inline constexpr double kForbidden = std::numeric_limits<double>::infinity();

// costs is row-major, rows x cols. Returns, per row, the assigned column or -1 (no column
// left, or only forbidden ones). Throws InvalidArgument when costs.size() != rows * cols.
std::vector<int> solveAssignment(const std::vector<double>& costs, int rows, int cols);

// Reusable form for hot loops: keeps its scratch buffers between calls.
class AssignmentSolver {
 public:
  const std::vector<int>& solve(const std::vector<double>& costs, int rows, int cols);

 private:
  std::vector<double> square_, u_, v_, minTo_;
  std::vector<int> rowOfCol_, way_, result_;
  std::vector<char> used_;
};

}  // namespace s4d::track
