// The heavy sweeps (label `slow`): Ipopt on thousands of random problems, and sap against the
// simplex on thousands of medium ones.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "planners/allocation/lp_solvers.h"
#include "planners/allocation/sap_solver.h"
#include "tests/planners/allocation/random_problems.h"

namespace lipbench::allocation {
namespace {

using testing::describe;
using testing::kAllWeightKinds;
using testing::kind_name;
using testing::random_problem;

double tolerance(double optimum, double relative) { return relative * std::max(1.0, optimum); }

TEST(SolverSweep, IpoptReachesTheOptimumWithinOneMillionthOnThousandsOfProblems) {
  std::mt19937_64 random(31337);
  SapSolver sap;
  IpoptSolver ipopt;
  int instances = 0;
  for (int repeat = 0; repeat < 10; ++repeat) {
    for (testing::WeightKind kind : kAllWeightKinds) {
      for (std::size_t robots = 1; robots <= 6; ++robots) {
        for (std::size_t skills = 1; skills <= 6; ++skills) {
          const AssignmentProblem problem = random_problem(random, robots, skills, kind);
          const Assignment optimum = *sap.solve(problem);
          const Result<Assignment> rounded = ipopt.solve(problem);
          ASSERT_TRUE(rounded.ok())
              << rounded.error().message << " on " << kind_name(kind) << " " << describe(problem);
          EXPECT_TRUE(check_assignment(problem, *rounded).ok()) << describe(problem);
          EXPECT_NEAR(rounded->objective, optimum.objective, tolerance(optimum.objective, 1e-6))
              << kind_name(kind) << " " << describe(problem);
          ++instances;
        }
      }
    }
  }
  EXPECT_GE(instances, 2000);
}

TEST(SolverSweep, SapAndSimplexAgreeOnThousandsOfMediumProblems) {
  std::mt19937_64 random(2718);
  std::uniform_int_distribution<std::size_t> size(1, 30);
  SapSolver sap;
  SimplexSolver simplex;
  for (int trial = 0; trial < 2000; ++trial) {
    const testing::WeightKind kind = kAllWeightKinds[trial % std::size(kAllWeightKinds)];
    const AssignmentProblem problem = random_problem(random, size(random), size(random), kind);
    const Assignment fast = *sap.solve(problem);
    const Result<Assignment> vertex = simplex.solve(problem);
    ASSERT_TRUE(vertex.ok()) << vertex.error().message;
    EXPECT_TRUE(check_assignment(problem, fast).ok()) << describe(problem);
    EXPECT_NEAR(fast.objective, vertex->objective, tolerance(vertex->objective, 1e-9))
        << kind_name(kind) << " " << describe(problem);
  }
}

}  // namespace
}  // namespace lipbench::allocation
