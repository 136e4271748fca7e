#include <gtest/gtest.h>

#include <random>

#include "planners/allocation/baseline_solvers.h"
#include "planners/allocation/sap_solver.h"
#include "tests/planners/allocation/random_problems.h"

namespace lipbench::allocation {
namespace {

Assignment solve_with_sap(const AssignmentProblem& problem) {
  SapSolver solver;
  Result<Assignment> result = solver.solve(problem);
  EXPECT_TRUE(result.ok());
  EXPECT_TRUE(check_assignment(problem, *result).ok());
  return *result;
}

TEST(SapSolver, EmptyProblemsGiveEmptyAssignments) {
  for (const auto& [robots, skills] : {std::pair{0, 0}, {0, 3}, {3, 0}}) {
    const Assignment assignment = solve_with_sap(AssignmentProblem(robots, skills));
    EXPECT_TRUE(assignment.pairs.empty());
    EXPECT_EQ(assignment.objective, 0.0);
  }
}

TEST(SapSolver, SolvesOneByOne) {
  const Assignment assignment = solve_with_sap(AssignmentProblem(1, 1, {0.25}));
  ASSERT_EQ(assignment.pairs.size(), 1u);
  EXPECT_EQ(assignment.objective, 0.25);
}

TEST(SapSolver, AllZeroProblemAssignsNothing) {
  EXPECT_TRUE(solve_with_sap(AssignmentProblem(3, 4)).pairs.empty());
  EXPECT_TRUE(solve_with_sap(AssignmentProblem(1, 1)).pairs.empty());
}

TEST(SapSolver, PicksTheBestSkillOfASingleRobotAndOfASingleSkill) {
  const Assignment row = solve_with_sap(AssignmentProblem(1, 4, {0.1, 0.9, 0.3, 0.9}));
  ASSERT_EQ(row.pairs.size(), 1u);
  EXPECT_EQ(row.objective, 0.9);
  const Assignment column = solve_with_sap(AssignmentProblem(4, 1, {0.1, 0.2, 0.8, 0.3}));
  ASSERT_EQ(column.pairs.size(), 1u);
  EXPECT_EQ(column.pairs[0], (AssignedPair{2, 0}));
}

TEST(SapSolver, BeatsTheGreedyTrap) {
  // Greedy takes (0,0) = 10 and then only (1,1) = 1; the optimum is 9 + 9.
  const AssignmentProblem problem(2, 2, {10, 9, 9, 1});
  const Assignment assignment = solve_with_sap(problem);
  EXPECT_EQ(assignment.objective, 18.0);
  EXPECT_EQ(assignment.pairs, (std::vector<AssignedPair>{{0, 1}, {1, 0}}));
}

TEST(SapSolver, NeverAssignsZeroWeightOrForbiddenPairs) {
  AssignmentProblem problem(3, 3, {5, 0, 0, 0, 0, 0, 0, 0, 4});
  problem.forbid(2, 2);
  const Assignment assignment = solve_with_sap(problem);
  EXPECT_EQ(assignment.pairs, (std::vector<AssignedPair>{{0, 0}}));
  EXPECT_EQ(assignment.objective, 5.0);
}

TEST(SapSolver, LeavesARobotIdleRatherThanTakeAForbiddenPair) {
  // A complete matching would force robot 1 onto a forbidden pair; "at most one" does not.
  AssignmentProblem problem(2, 2, {1, 1, 1, 0});
  problem.forbid(1, 1);
  problem.forbid(1, 0);
  const Assignment assignment = solve_with_sap(problem);
  ASSERT_EQ(assignment.pairs.size(), 1u);
  EXPECT_EQ(assignment.pairs[0].robot, 0u);
}

TEST(SapSolver, SolvesBothRectangularShapes) {
  // The paper's kind of instance: 3 robots, 5 skills, and its transpose.
  const std::vector<double> weights = {0.9,  0.8, 0.0,  0.7, 0.75,  //
                                       0.85, 0.0, 0.95, 0.6, 0.7,   //
                                       1.0,  1.0, 0.0,  0.0, 0.0};
  const AssignmentProblem wide(3, 5, weights);
  std::vector<double> transposed(15);
  for (std::size_t j = 0; j < 3; ++j) {
    for (std::size_t k = 0; k < 5; ++k) transposed[k * 3 + j] = weights[j * 5 + k];
  }
  const AssignmentProblem tall(5, 3, transposed);
  BruteForceSolver brute;
  EXPECT_DOUBLE_EQ(solve_with_sap(wide).objective, brute.solve(wide)->objective);
  EXPECT_DOUBLE_EQ(solve_with_sap(tall).objective, brute.solve(tall)->objective);
  EXPECT_DOUBLE_EQ(solve_with_sap(wide).objective, 0.9 + 0.95 + 1.0);
}

TEST(SapSolver, SameMatrixGivesTheSameAssignmentWhenOptimaTie) {
  std::mt19937_64 random(11);
  SapSolver reused;
  for (int trial = 0; trial < 50; ++trial) {
    const AssignmentProblem problem = testing::random_problem(
        random, 1 + trial % 9, 1 + (trial * 7) % 11, testing::WeightKind::small_integers);
    const Assignment first = *reused.solve(problem);
    const Assignment again = *reused.solve(problem);
    SapSolver fresh;
    const Assignment from_fresh = *fresh.solve(problem);
    EXPECT_EQ(first.pairs, again.pairs) << testing::describe(problem);
    EXPECT_EQ(first.pairs, from_fresh.pairs) << testing::describe(problem);
  }
}

TEST(SapSolver, AllEqualWeightsGiveAFullAssignment) {
  for (const auto& [robots, skills] : {std::pair{4, 4}, {3, 7}, {7, 3}, {16, 16}, {9, 20}}) {
    std::mt19937_64 random(1);
    const Assignment assignment = solve_with_sap(
        testing::random_problem(random, robots, skills, testing::WeightKind::all_equal));
    EXPECT_EQ(assignment.pairs.size(), std::size_t(std::min(robots, skills)));
  }
}

TEST(SapSolver, WorkspaceIsReusedAcrossShapesWithoutStaleState) {
  // Large first, then small, wide and tall: results must match a fresh solver every time.
  std::mt19937_64 random(5);
  SapSolver reused;
  for (const auto& [robots, skills] :
       {std::pair{40, 40}, {3, 5}, {25, 9}, {1, 1}, {9, 25}, {2, 2}, {33, 17}}) {
    for (testing::WeightKind kind : testing::kAllWeightKinds) {
      const AssignmentProblem problem = testing::random_problem(random, robots, skills, kind);
      SapSolver fresh;
      EXPECT_EQ(reused.solve(problem)->pairs, fresh.solve(problem)->pairs)
          << robots << "x" << skills << " " << testing::kind_name(kind);
    }
  }
}

TEST(SapSolver, SolveIntoMatchesSolveAndReusesTheOutput) {
  std::mt19937_64 random(8);
  SapSolver solver;
  Assignment out;
  for (int trial = 0; trial < 20; ++trial) {
    const AssignmentProblem problem =
        testing::random_problem(random, 1 + trial % 6, 1 + trial % 4, testing::WeightKind::uniform);
    solver.solve_into(problem, out);
    const Assignment expected = *solver.solve(problem);
    EXPECT_EQ(out.pairs, expected.pairs);
    EXPECT_EQ(out.objective, expected.objective);
  }
}

TEST(SapSolver, ReachesTheBruteForceOptimumOnDenseIntegerTies) {
  // Many columns at equal distance: exercises the preference for unmatched columns.
  std::mt19937_64 random(3);
  BruteForceSolver brute;
  for (int trial = 0; trial < 200; ++trial) {
    const AssignmentProblem problem =
        testing::random_problem(random, 7, 7, testing::WeightKind::binary);
    EXPECT_EQ(solve_with_sap(problem).objective, brute.solve(problem)->objective)
        << testing::describe(problem);
  }
}

}  // namespace
}  // namespace lipbench::allocation
