#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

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

}  // namespace
}  // namespace lipbench::allocation
