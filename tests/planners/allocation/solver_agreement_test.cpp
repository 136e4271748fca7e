// All solvers on thousands of random problems: ties, forbidden pairs, all-zero rows and columns,
// 0/1 weights, both rectangular shapes.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "planners/allocation/baseline_solvers.h"
#include "planners/allocation/lp_solvers.h"
#include "planners/allocation/sap_solver.h"
#include "tests/planners/allocation/random_problems.h"

namespace lipbench::allocation {
namespace {

using testing::describe;
using testing::kAllWeightKinds;
using testing::kind_name;
using testing::random_problem;

// Solves and checks validity; returns the objective, or NaN after recording a failure.
double valid_objective(AssignmentSolver& solver, const AssignmentProblem& problem) {
  const Result<Assignment> result = solver.solve(problem);
  if (!result.ok()) {
    ADD_FAILURE() << solver.name() << " failed: " << result.error().message << " on "
                  << describe(problem);
    return std::nan("");
  }
  const Status<> valid = check_assignment(problem, *result);
  EXPECT_TRUE(valid.ok()) << solver.name() << ": " << valid.error().message << " on "
                          << describe(problem);
  return result->objective;
}

double tolerance(double optimum, double relative) { return relative * std::max(1.0, optimum); }

TEST(SolverAgreement, SapSimplexAndBruteReachTheSameOptimumAndGreedyNeverExceedsIt) {
  std::mt19937_64 random(20240501);
  SapSolver sap;
  SimplexSolver simplex;
  BruteForceSolver brute;
  GreedySolver greedy;
  int instances = 0;
  for (int repeat = 0; repeat < 12; ++repeat) {
    for (testing::WeightKind kind : kAllWeightKinds) {
      for (std::size_t robots = 0; robots <= 6; ++robots) {
        for (std::size_t skills = 0; skills <= 6; ++skills) {
          const AssignmentProblem problem = random_problem(random, robots, skills, kind);
          const double optimum = valid_objective(brute, problem);
          SCOPED_TRACE(kind_name(kind) + " " + describe(problem));
          EXPECT_NEAR(valid_objective(sap, problem), optimum, tolerance(optimum, 1e-12));
          EXPECT_NEAR(valid_objective(simplex, problem), optimum, tolerance(optimum, 1e-9));
          const double greedy_objective = valid_objective(greedy, problem);
          EXPECT_LE(greedy_objective, optimum + tolerance(optimum, 1e-12));
          EXPECT_GE(greedy_objective, 0.5 * optimum - tolerance(optimum, 1e-12));
          ++instances;
        }
      }
    }
  }
  EXPECT_GE(instances, 3000);
}

TEST(SolverAgreement, IpoptReachesTheOptimumWithinOneMillionthAfterRounding) {
  // One sweep over every kind and shape up to 6x6; the slow suite repeats it with more seeds.
  std::mt19937_64 random(7);
  SapSolver sap;
  IpoptSolver ipopt;
  for (testing::WeightKind kind : kAllWeightKinds) {
    for (std::size_t robots = 1; robots <= 6; ++robots) {
      for (std::size_t skills = 1; skills <= 6; ++skills) {
        const AssignmentProblem problem = random_problem(random, robots, skills, kind);
        SCOPED_TRACE(kind_name(kind) + " " + describe(problem));
        const double optimum = valid_objective(sap, problem);
        EXPECT_NEAR(valid_objective(ipopt, problem), optimum, tolerance(optimum, 1e-6));
      }
    }
  }
}

TEST(SolverAgreement, SapAndSimplexAgreeOnMediumRectangularProblems) {
  std::mt19937_64 random(99);
  std::uniform_int_distribution<std::size_t> size(1, 45);
  SapSolver sap;
  SimplexSolver simplex;
  for (int trial = 0; trial < 300; ++trial) {
    const testing::WeightKind kind = kAllWeightKinds[trial % std::size(kAllWeightKinds)];
    const AssignmentProblem problem = random_problem(random, size(random), size(random), kind);
    SCOPED_TRACE(kind_name(kind) + " " + std::to_string(problem.robots()) + "x" +
                 std::to_string(problem.skills()));
    const double optimum = valid_objective(simplex, problem);
    EXPECT_NEAR(valid_objective(sap, problem), optimum, tolerance(optimum, 1e-9));
  }
}

TEST(SolverAgreement, SapAndSimplexAgreeOnLargerProblemsOfBothShapes) {
  std::mt19937_64 random(4);
  SapSolver sap;
  SimplexSolver simplex;
  for (const auto& [robots, skills] : {std::pair{120, 120}, {40, 200}, {200, 40}}) {
    for (testing::WeightKind kind : kAllWeightKinds) {
      const AssignmentProblem problem = random_problem(random, robots, skills, kind);
      SCOPED_TRACE(kind_name(kind) + " " + std::to_string(robots) + "x" + std::to_string(skills));
      const double optimum = valid_objective(simplex, problem);
      EXPECT_NEAR(valid_objective(sap, problem), optimum, tolerance(optimum, 1e-9));
    }
  }
}

TEST(SolverAgreement, IpoptReachesTheOptimumOnMediumProblems) {
  std::mt19937_64 random(12);
  SapSolver sap;
  IpoptSolver ipopt;
  for (const auto& [robots, skills] : {std::pair{20, 20}, {10, 30}, {30, 10}}) {
    for (testing::WeightKind kind : kAllWeightKinds) {
      const AssignmentProblem problem = random_problem(random, robots, skills, kind);
      SCOPED_TRACE(kind_name(kind) + " " + std::to_string(robots) + "x" + std::to_string(skills));
      const double optimum = valid_objective(sap, problem);
      EXPECT_NEAR(valid_objective(ipopt, problem), optimum, tolerance(optimum, 1e-6));
    }
  }
}

}  // namespace
}  // namespace lipbench::allocation
