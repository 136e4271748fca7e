// The solver-independent tie-break: every exact solver gives the same assignment for the same
// weights, and that assignment is the documented canonical one.

#include <gtest/gtest.h>

#include <random>

#include "planners/allocation/solvers.h"
#include "planners/allocation/tie_break.h"
#include "tests/planners/allocation/random_problems.h"

namespace lipbench::allocation {
namespace {

using testing::describe;
using testing::random_problem;
using testing::WeightKind;

const std::vector<std::string_view> kExact{"sap", "simplex", "ipopt", "brute"};

TEST(TieBreak, EqualWeightsGiveEachRobotInOrderTheLowestNumberedSkill) {
  // Four weights of 0.7 (two arms, two roots, each arm as far from both): every solver's tie.
  AssignmentProblem problem(2, 2, {0.7, 0.7, 0.7, 0.7});
  for (auto name : kExact) {
    auto solver = make_solver(name);
    auto result = canonical_optimum(*solver, problem);
    ASSERT_TRUE(result) << name;
    EXPECT_EQ(result->pairs, (std::vector<AssignedPair>{{0, 0}, {1, 1}})) << name;
    EXPECT_DOUBLE_EQ(result->objective, 1.4);
  }
}

TEST(TieBreak, KeepsTheOptimumAndLeavesARobotIdleOnlyWhenItMustBe) {
  // Robot 0 prefers skill 0 only when that keeps the optimum: here skill 0 belongs to robot 1.
  AssignmentProblem problem(3, 2, {0.5, 0.5, 1.0, 0.0, 0.5, 0.5});
  auto solver = make_solver("sap");
  auto result = canonical_optimum(*solver, problem);
  ASSERT_TRUE(result);
  EXPECT_EQ(result->pairs, (std::vector<AssignedPair>{{0, 1}, {1, 0}}));
  EXPECT_DOUBLE_EQ(result->objective, 1.5);
}

TEST(TieBreak, AllExactSolversAgreeOnRandomTiedProblems) {
  std::mt19937_64 random(22);
  for (int round = 0; round < 60; ++round) {
    const std::size_t robots = 1 + round % 4, skills = 1 + (round / 4) % 5;
    const WeightKind kind = round % 2 ? WeightKind::small_integers : WeightKind::binary;
    AssignmentProblem problem = random_problem(random, robots, skills, kind);
    std::optional<std::vector<AssignedPair>> first;
    for (auto name : kExact) {
      if (name == "ipopt" && round % 4 != 0) continue;  // the interior-point solver is slow
      auto solver = make_solver(name);
      auto result = canonical_optimum(*solver, problem);
      ASSERT_TRUE(result) << name << " on " << describe(problem);
      ASSERT_TRUE(check_assignment(problem, *result)) << name;
      if (!first) first = result->pairs;
      EXPECT_EQ(result->pairs, *first) << name << " on " << describe(problem);
    }
  }
}

}  // namespace
}  // namespace lipbench::allocation
