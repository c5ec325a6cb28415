#pragma once
// Linear assignment (Hungarian method with shortest augmenting paths, as Jonker-Volgenant).

#include <vector>

#include <Eigen/Core>

namespace mvtrack {

// Costs at or above this value (and +infinity, and NaN) mark a forbidden pair.
inline constexpr double kForbiddenCost = 1e15;

// Minimum-cost assignment of rows to columns of a rectangular cost matrix. Entries that are
// +infinity (or >= kForbiddenCost) are forbidden. Returns, for each row, its column or -1.
//
// Promises: every column is used at most once and no forbidden pair is ever returned. Among
// all assignments it first maximises the number of assigned (allowed) pairs, then minimises
// their total cost: the rule py-motmetrics applies (it replaces forbidden edges by one
// expensive enough that no optimum uses them while an allowed alternative exists). A row whose
// every entry is forbidden gets -1; an empty matrix gives an empty result. Exact, O(n^2 m)
// for n = min(rows, cols), m = max(rows, cols), and deterministic: equal inputs give equal
// outputs, ties broken by the lowest index. Negative costs are allowed; -infinity is a bug.
std::vector<int> MinCostAssignment(const Eigen::MatrixXd& cost);

}  // namespace mvtrack
