#include "mvtrack/util/assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

bool IsForbidden(double c) { return !(c < kForbiddenCost); }  // true for NaN too

// Hungarian method with potentials for rows <= cols on a dense, all-finite matrix (e-maxx
// formulation of the shortest augmenting path algorithm). Returns the column of each row.
std::vector<int> SolveDense(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows());
  const int m = static_cast<int>(a.cols());
  const double kInf = std::numeric_limits<double>::infinity();
  // 1-based arrays; p[j] is the row assigned to column j (0: none), way[] the path back.
  std::vector<double> u(static_cast<size_t>(n) + 1, 0.0), v(static_cast<size_t>(m) + 1, 0.0);
  std::vector<int> p(static_cast<size_t>(m) + 1, 0), way(static_cast<size_t>(m) + 1, 0);
  std::vector<double> minv(static_cast<size_t>(m) + 1);
  std::vector<char> used(static_cast<size_t>(m) + 1);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), kInf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[static_cast<size_t>(j0)] = 1;
      const int i0 = p[static_cast<size_t>(j0)];
      double delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[static_cast<size_t>(j)]) continue;
        const double cur = a(i0 - 1, j - 1) - u[static_cast<size_t>(i0)] - v[static_cast<size_t>(j)];
        if (cur < minv[static_cast<size_t>(j)]) {
          minv[static_cast<size_t>(j)] = cur;
          way[static_cast<size_t>(j)] = j0;
        }
        if (minv[static_cast<size_t>(j)] < delta) {
          delta = minv[static_cast<size_t>(j)];
          j1 = j;
        }
      }
      MVTRACK_CHECK(j1 > 0);
      for (int j = 0; j <= m; ++j) {
        if (used[static_cast<size_t>(j)]) {
          u[static_cast<size_t>(p[static_cast<size_t>(j)])] += delta;
          v[static_cast<size_t>(j)] -= delta;
        } else {
          minv[static_cast<size_t>(j)] -= delta;
        }
      }
      j0 = j1;
    } while (p[static_cast<size_t>(j0)] != 0);
    do {
      const int j1 = way[static_cast<size_t>(j0)];
      p[static_cast<size_t>(j0)] = p[static_cast<size_t>(j1)];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> row_to_col(static_cast<size_t>(n), -1);
  for (int j = 1; j <= m; ++j)
    if (p[static_cast<size_t>(j)] != 0) row_to_col[static_cast<size_t>(p[static_cast<size_t>(j)] - 1)] = j - 1;
  return row_to_col;
}

}  // namespace

std::vector<int> MinCostAssignment(const Eigen::MatrixXd& cost) {
  const Eigen::Index rows = cost.rows();
  const Eigen::Index cols = cost.cols();
  std::vector<int> result(static_cast<size_t>(rows), -1);
  if (rows == 0 || cols == 0) return result;

  double min_cost = std::numeric_limits<double>::infinity();
  double max_cost = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j) {
      const double c = cost(i, j);
      MVTRACK_CHECK_MSG(!(std::isinf(c) && c < 0), "cost ({}, {}) is -infinity", i, j);
      if (IsForbidden(c)) continue;
      min_cost = std::min(min_cost, c);
      max_cost = std::max(max_cost, c);
    }
  if (min_cost > max_cost) return result;  // everything forbidden

  // Shift allowed costs to [0, range] and give forbidden pairs a cost larger than any
  // complete assignment of allowed ones could save: an optimum then uses a forbidden pair
  // only where no allowed alternative keeps the number of allowed pairs.
  const Eigen::Index r = std::min(rows, cols);
  const double range = max_cost - min_cost;
  const double expensive = (range + 1.0) * static_cast<double>(r + 1);
  const bool transpose = rows > cols;
  Eigen::MatrixXd a = transpose ? Eigen::MatrixXd(cost.transpose()) : cost;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      a(i, j) = IsForbidden(a(i, j)) ? expensive : a(i, j) - min_cost;

  const std::vector<int> assigned = SolveDense(a);
  for (size_t k = 0; k < assigned.size(); ++k) {
    const int other = assigned[k];
    if (other < 0) continue;
    const int row = transpose ? other : static_cast<int>(k);
    const int col = transpose ? static_cast<int>(k) : other;
    if (!IsForbidden(cost(row, col))) result[static_cast<size_t>(row)] = col;
  }
  return result;
}

}  // namespace mvtrack
