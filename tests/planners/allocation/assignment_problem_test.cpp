#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "planners/allocation/assignment.h"

namespace lipbench::allocation {
namespace {

TEST(AssignmentProblem, NewProblemHasNoExecutablePair) {
  const AssignmentProblem problem(2, 3);
  EXPECT_EQ(problem.robots(), 2u);
  EXPECT_EQ(problem.skills(), 3u);
  for (std::size_t j = 0; j < 2; ++j) {
    for (std::size_t k = 0; k < 3; ++k) EXPECT_FALSE(problem.executable(j, k));
  }
}

TEST(AssignmentProblem, StoresWeightsRowMajorByRobot) {
  const AssignmentProblem problem(2, 3, {1, 2, 3, 4, 5, 6});
  EXPECT_EQ(problem.weight(0, 2), 3.0);
  EXPECT_EQ(problem.weight(1, 0), 4.0);
  EXPECT_EQ(problem.row(1)[1], 5.0);
  EXPECT_EQ(problem.weights().size(), 6u);
}

TEST(AssignmentProblem, RejectsWrongWeightCount) {
  EXPECT_THROW(AssignmentProblem(2, 2, {1, 2, 3}), std::invalid_argument);
}

TEST(AssignmentProblem, RejectsNanInfiniteAndNegativeWeights) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(AssignmentProblem(1, 2, {1, nan}), std::invalid_argument);
  EXPECT_THROW(AssignmentProblem(1, 2, {inf, 1}), std::invalid_argument);
  EXPECT_THROW(AssignmentProblem(1, 2, {1, -0.5}), std::invalid_argument);
  AssignmentProblem problem(1, 1);
  EXPECT_THROW(problem.set_weight(0, 0, nan), std::invalid_argument);
  EXPECT_THROW(problem.set_weight(0, 0, -inf), std::invalid_argument);
}

TEST(AssignmentProblem, SetWeightOutsideTheProblemThrows) {
  AssignmentProblem problem(2, 2);
  EXPECT_THROW(problem.set_weight(2, 0, 1.0), std::out_of_range);
  EXPECT_THROW(problem.forbid(0, 5), std::out_of_range);
}

TEST(AssignmentProblem, ForbiddenPairIsNotExecutable) {
  AssignmentProblem problem(1, 2, {0.5, 0.7});
  problem.forbid(0, 1);
  EXPECT_TRUE(problem.executable(0, 0));
  EXPECT_FALSE(problem.executable(0, 1));
  EXPECT_EQ(problem.weight(0, 1), 0.0);
}

TEST(CheckAssignment, AcceptsAValidAssignment) {
  const AssignmentProblem problem(2, 2, {1, 2, 3, 4});
  const Assignment assignment{{{0, 1}, {1, 0}}, 5.0};
  EXPECT_TRUE(check_assignment(problem, assignment).ok());
}

TEST(CheckAssignment, RejectsARobotTwice) {
  const AssignmentProblem problem(2, 2, {1, 2, 3, 4});
  const Assignment assignment{{{0, 0}, {0, 1}}, 3.0};
  const Status<> status = check_assignment(problem, assignment);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.error().message.find("not in increasing robot order"), std::string::npos);
}

TEST(CheckAssignment, RejectsASkillTwice) {
  const AssignmentProblem problem(2, 2, {1, 2, 3, 4});
  const Status<> status = check_assignment(problem, {{{0, 1}, {1, 1}}, 6.0});
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.error().message.find("skill assigned twice"), std::string::npos);
}

TEST(CheckAssignment, RejectsANonExecutablePair) {
  AssignmentProblem problem(2, 2, {1, 2, 3, 4});
  problem.forbid(1, 0);
  const Status<> status = check_assignment(problem, {{{0, 1}, {1, 0}}, 2.0});
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.error().message.find("not executable"), std::string::npos);
}

TEST(CheckAssignment, RejectsAWrongObjectiveAndOutOfRangeIndices) {
  const AssignmentProblem problem(2, 2, {1, 2, 3, 4});
  EXPECT_FALSE(check_assignment(problem, {{{0, 1}}, 2.5}).ok());
  EXPECT_FALSE(check_assignment(problem, {{{0, 2}}, 0.0}).ok());
}

TEST(NormalizeAssignment, SortsByRobotDropsZeroPairsAndRecomputesObjective) {
  AssignmentProblem problem(3, 3, {1, 2, 3, 4, 5, 6, 7, 8, 9});
  problem.forbid(1, 1);
  Assignment assignment{{{2, 0}, {1, 1}, {0, 2}}, 0.0};
  normalize_assignment(problem, assignment);
  ASSERT_EQ(assignment.pairs.size(), 2u);
  EXPECT_EQ(assignment.pairs[0], (AssignedPair{0, 2}));
  EXPECT_EQ(assignment.pairs[1], (AssignedPair{2, 0}));
  EXPECT_EQ(assignment.objective, 10.0);
  EXPECT_TRUE(check_assignment(problem, assignment).ok());
}

}  // namespace
}  // namespace lipbench::allocation
