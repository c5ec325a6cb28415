#include "mvtrack/util/assignment.h"

#include <limits>
#include <random>
#include <set>

#include <gtest/gtest.h>

namespace mvtrack {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Objective {
  int num_assigned = 0;
  double total_cost = 0.0;
};

// Checks that `assignment` is valid for `cost` and returns its objective.
Objective Evaluate(const Eigen::MatrixXd& cost, const std::vector<int>& assignment) {
  EXPECT_EQ(static_cast<Eigen::Index>(assignment.size()), cost.rows());
  Objective objective;
  std::set<int> used;
  for (size_t i = 0; i < assignment.size(); ++i) {
    const int j = assignment[i];
    if (j < 0) continue;
    EXPECT_LT(j, cost.cols());
    EXPECT_TRUE(used.insert(j).second) << "column " << j << " used twice";
    EXPECT_LT(cost(static_cast<Eigen::Index>(i), j), kForbiddenCost) << "forbidden pair used";
    ++objective.num_assigned;
    objective.total_cost += cost(static_cast<Eigen::Index>(i), j);
  }
  return objective;
}

// Exhaustive search: most allowed pairs first, then least cost.
void BruteForce(const Eigen::MatrixXd& cost, int row, std::vector<char>& used, Objective current,
                Objective& best) {
  if (row == cost.rows()) {
    if (current.num_assigned > best.num_assigned ||
        (current.num_assigned == best.num_assigned && current.total_cost < best.total_cost - 1e-9))
      best = current;
    return;
  }
  BruteForce(cost, row + 1, used, current, best);
  for (Eigen::Index j = 0; j < cost.cols(); ++j) {
    if (used[static_cast<size_t>(j)] || !(cost(row, j) < kForbiddenCost)) continue;
    used[static_cast<size_t>(j)] = 1;
    BruteForce(cost, row + 1, used, {current.num_assigned + 1, current.total_cost + cost(row, j)},
               best);
    used[static_cast<size_t>(j)] = 0;
  }
}

TEST(MinCostAssignment, EmptyMatrices) {
  EXPECT_TRUE(MinCostAssignment(Eigen::MatrixXd(0, 0)).empty());
  EXPECT_TRUE(MinCostAssignment(Eigen::MatrixXd(0, 3)).empty());
  EXPECT_EQ(MinCostAssignment(Eigen::MatrixXd(2, 0)), (std::vector<int>{-1, -1}));
}

TEST(MinCostAssignment, KnownSquareCase) {
  // Row-wise greedy would take (0,0)=1 and force (1,1)=10 (total 11); the optimum is 2+3=5.
  Eigen::MatrixXd cost(2, 2);
  cost << 1, 2, 3, 10;
  EXPECT_EQ(MinCostAssignment(cost), (std::vector<int>{1, 0}));
}

TEST(MinCostAssignment, RectangularBothWays) {
  Eigen::MatrixXd wide(2, 4);
  wide << 5, 4, 1, 9,
          5, 1, 2, 9;
  EXPECT_EQ(MinCostAssignment(wide), (std::vector<int>{2, 1}));
  EXPECT_EQ(MinCostAssignment(Eigen::MatrixXd(wide.transpose())), (std::vector<int>{-1, 1, 0, -1}));
}

TEST(MinCostAssignment, ForbiddenPairsNeverUsed) {
  Eigen::MatrixXd cost(3, 2);
  cost << kInf, kInf,
          0.5, kInf,
          0.1, kForbiddenCost;
  // Row 0 has nothing allowed; rows 1 and 2 compete for column 0; column 1 is all forbidden.
  EXPECT_EQ(MinCostAssignment(cost), (std::vector<int>{-1, -1, 0}));
  Eigen::MatrixXd all_forbidden = Eigen::MatrixXd::Constant(2, 3, kInf);
  EXPECT_EQ(MinCostAssignment(all_forbidden), (std::vector<int>{-1, -1}));
  Eigen::MatrixXd nan_cost(1, 2);
  nan_cost << std::numeric_limits<double>::quiet_NaN(), 3.0;
  EXPECT_EQ(MinCostAssignment(nan_cost), (std::vector<int>{1}));
}

TEST(MinCostAssignment, PrefersMoreAllowedPairsOverLowerCost) {
  // Taking (0,0)=0 alone leaves row 1 without a column; (0,1)+(1,0) assigns both.
  Eigen::MatrixXd cost(2, 2);
  cost << 0, 100,
          50, kInf;
  EXPECT_EQ(MinCostAssignment(cost), (std::vector<int>{1, 0}));
}

TEST(MinCostAssignment, DeterministicTies) {
  const Eigen::MatrixXd ties = Eigen::MatrixXd::Ones(3, 3);
  const std::vector<int> first = MinCostAssignment(ties);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(MinCostAssignment(ties), first);
  EXPECT_EQ(Evaluate(ties, first).num_assigned, 3);
}

TEST(MinCostAssignment, MatchesBruteForceOnRandomSmallMatrices) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> size_dist(1, 5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 3000; ++trial) {
    const int rows = size_dist(rng), cols = size_dist(rng);
    const double forbidden_share = (trial % 3) * 0.3;
    const bool integer_costs = trial % 2 == 0;  // many ties
    Eigen::MatrixXd cost(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) {
        const double c = integer_costs ? std::floor(unit(rng) * 4.0) - 1.0 : unit(rng) * 10.0 - 3.0;
        cost(i, j) = unit(rng) < forbidden_share ? kInf : c;
      }
    const Objective got = Evaluate(cost, MinCostAssignment(cost));
    Objective best{-1, 0.0};
    std::vector<char> used(static_cast<size_t>(cols), 0);
    BruteForce(cost, 0, used, {0, 0.0}, best);
    ASSERT_EQ(got.num_assigned, best.num_assigned) << "trial " << trial << "\n" << cost;
    ASSERT_NEAR(got.total_cost, best.total_cost, 1e-9) << "trial " << trial << "\n" << cost;
  }
}

}  // namespace
}  // namespace mvtrack
