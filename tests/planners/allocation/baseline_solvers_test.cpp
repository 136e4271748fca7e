#include <gtest/gtest.h>

#include <stdexcept>

#include "planners/allocation/baseline_solvers.h"

namespace lipbench::allocation {
namespace {

TEST(GreedySolver, TakesTheHighestWeightFirstEvenWhenThatIsNotOptimal) {
  GreedySolver greedy;
  const Assignment assignment = *greedy.solve(AssignmentProblem(2, 2, {10, 9, 9, 1}));
  EXPECT_EQ(assignment.pairs, (std::vector<AssignedPair>{{0, 0}, {1, 1}}));
  EXPECT_EQ(assignment.objective, 11.0);
}

TEST(GreedySolver, BreaksTiesByRobotThenSkillIndex) {
  GreedySolver greedy;
  const Assignment assignment = *greedy.solve(AssignmentProblem(2, 3, {1, 1, 1, 1, 1, 1}));
  EXPECT_EQ(assignment.pairs, (std::vector<AssignedPair>{{0, 0}, {1, 1}}));
}

TEST(GreedySolver, SkipsZeroWeightAndForbiddenPairs) {
  AssignmentProblem problem(2, 2, {0, 3, 2, 0});
  problem.forbid(0, 1);
  GreedySolver greedy;
  const Assignment assignment = *greedy.solve(problem);
  EXPECT_EQ(assignment.pairs, (std::vector<AssignedPair>{{1, 0}}));
  EXPECT_TRUE(check_assignment(problem, assignment).ok());
}

TEST(BruteForceSolver, FindsTheOptimumOfTheGreedyTrap) {
  BruteForceSolver brute;
  EXPECT_EQ(brute.solve(AssignmentProblem(2, 2, {10, 9, 9, 1}))->objective, 18.0);
}

TEST(BruteForceSolver, ReturnsTheLexicographicallySmallestOptimum) {
  // Every full assignment ties; robot 0 takes skill 0, robot 1 skill 1, ...
  BruteForceSolver brute;
  const Assignment assignment = *brute.solve(AssignmentProblem(3, 3, std::vector<double>(9, 1)));
  EXPECT_EQ(assignment.pairs, (std::vector<AssignedPair>{{0, 0}, {1, 1}, {2, 2}}));
}

TEST(BruteForceSolver, HandlesEmptyAndAllZeroProblems) {
  BruteForceSolver brute;
  EXPECT_TRUE(brute.solve(AssignmentProblem())->pairs.empty());
  EXPECT_TRUE(brute.solve(AssignmentProblem(2, 3))->pairs.empty());
}

TEST(BruteForceSolver, CountsAssignmentsOfTheCompleteGraph) {
  EXPECT_EQ(BruteForceSolver::assignment_count(0, 5), 1.0);
  EXPECT_EQ(BruteForceSolver::assignment_count(1, 3), 4.0);
  EXPECT_EQ(BruteForceSolver::assignment_count(2, 2), 7.0);  // empty, 4 singles, 2 pairs
  EXPECT_EQ(BruteForceSolver::assignment_count(3, 2), BruteForceSolver::assignment_count(2, 3));
}

TEST(BruteForceSolver, RefusesProblemsTooLargeToEnumerate) {
  BruteForceSolver brute;
  EXPECT_THROW(brute.solve(AssignmentProblem(12, 12)), std::invalid_argument);
}

}  // namespace
}  // namespace lipbench::allocation
