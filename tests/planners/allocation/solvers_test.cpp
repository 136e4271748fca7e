#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "planners/allocation/lp_solvers.h"
#include "planners/allocation/solvers.h"

namespace lipbench::allocation {
namespace {

TEST(MakeSolver, MakesEveryNamedSolverWithThatName) {
  ASSERT_EQ(solver_names().size(), 5u);
  EXPECT_EQ(solver_names()[0], "sap");
  for (const std::string_view name : solver_names()) {
    const std::unique_ptr<AssignmentSolver> solver = make_solver(name);
    EXPECT_EQ(solver->name(), name);
    EXPECT_EQ(solver->exact(), name != "greedy");
  }
}

TEST(MakeSolver, UnknownNameListsTheKnownOnes) {
  try {
    make_solver("hungarian");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(),
                 "unknown assignment solver 'hungarian' (known: sap, ipopt, simplex, greedy, "
                 "brute)");
  }
}

// A 3x3 problem scaled by 2^exponent: weights k * 2^exponent with small integers k, exact
// for every exponent used below (subnormal ones included).
AssignmentProblem small_problem_scaled(int exponent) {
  std::vector<double> weights = {9, 8, 0, 7, 0, 6, 0, 5, 1};
  for (double& weight : weights) weight = std::ldexp(weight, exponent);
  return AssignmentProblem(3, 3, std::move(weights));
}

TEST(EverySolver, FindsTheSameOptimumForHugeAndSubnormalWeights) {
  // The unscaled optimum: 9 + 6 + 5 = 20.
  const std::vector<AssignedPair> optimum = {{0, 0}, {1, 2}, {2, 1}};
  for (const int exponent : {0, 1010, -1070, -600, 600}) {
    const AssignmentProblem problem = small_problem_scaled(exponent);
    for (const std::string_view name : solver_names()) {
      const Result<Assignment> assignment = make_solver(name)->solve(problem);
      ASSERT_TRUE(assignment.ok())
          << name << " 2^" << exponent << ": " << assignment.error().message;
      EXPECT_EQ(assignment->pairs, optimum) << name << " 2^" << exponent;
      EXPECT_EQ(assignment->objective, std::ldexp(20.0, exponent)) << name << " 2^" << exponent;
      EXPECT_TRUE(check_assignment(problem, *assignment).ok()) << name;
    }
  }
}

TEST(LpSolvers, RefuseProblemsAboveTheirSizeLimitWithAnError) {
  // One more executable pair than the limit, as a 1 x (limit + 1) row: cheap to build, and the
  // guard comes before any LP is built by GLPK or Ipopt.
  const AssignmentProblem problem(1, SimplexSolver::kMaxVariables + 1,
                                  std::vector<double>(SimplexSolver::kMaxVariables + 1, 1.0));
  for (const std::string_view name : {"simplex", "ipopt"}) {
    const Result<Assignment> assignment = make_solver(name)->solve(problem);
    ASSERT_FALSE(assignment.ok()) << name;
    EXPECT_NE(assignment.error().message.find("executable pairs, more than the"), std::string::npos)
        << assignment.error().message;
    EXPECT_NE(assignment.error().message.find("use --solver sap"), std::string::npos);
  }
  EXPECT_TRUE(make_solver("sap")->solve(problem).ok());
}

TEST(DescribeIpoptStatus, SaysWhatTheStatusMeans) {
  EXPECT_EQ(describe_ipopt_status(-13),
            "a NaN or infinite number appeared in the objective or constraints (Ipopt status -13)");
  EXPECT_EQ(describe_ipopt_status(-1), "the iteration limit was reached (Ipopt status -1)");
  EXPECT_EQ(describe_ipopt_status(42), "an unknown status (Ipopt status 42)");
}

TEST(ObjectiveBound, IsTheSmallerOfTheRowAndColumnMaximumSums) {
  // Row maxima 9 + 7 + 5 = 21, column maxima 9 + 8 + 6 = 23.
  EXPECT_EQ(objective_bound(small_problem_scaled(0)), 21.0);
  EXPECT_EQ(objective_bound(AssignmentProblem{}), 0.0);
  const double huge = std::numeric_limits<double>::max() / 2;
  EXPECT_EQ(objective_bound(AssignmentProblem(2, 2, {huge, 0, 0, huge})),
            std::numeric_limits<double>::max());
  EXPECT_TRUE(std::isinf(objective_bound(AssignmentProblem(2, 2, {huge, 0, 0, huge * 1.5}))));
}

TEST(UnitScaleExponent, BringsTheLargestWeightIntoHalfToOne) {
  EXPECT_EQ(unit_scale_exponent(0.0), 0);
  EXPECT_EQ(unit_scale_exponent(1.0), -1);
  EXPECT_EQ(unit_scale_exponent(0.75), 0);
  const double subnormal = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(std::ldexp(subnormal, unit_scale_exponent(subnormal)), 0.5);
  const double largest = std::numeric_limits<double>::max();
  const double scaled = std::ldexp(largest, unit_scale_exponent(largest));
  EXPECT_GE(scaled, 0.5);
  EXPECT_LT(scaled, 1.0);
}

}  // namespace
}  // namespace lipbench::allocation
