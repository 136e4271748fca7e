#include "planners/allocation/solvers.h"

#include <array>
#include <stdexcept>
#include <string>

#include "planners/allocation/baseline_solvers.h"
#include "planners/allocation/lp_solvers.h"
#include "planners/allocation/sap_solver.h"

namespace lipbench::allocation {
namespace {
constexpr std::array<std::string_view, 5> kSolverNames = {"sap", "ipopt", "simplex", "greedy",
                                                          "brute"};
}  // namespace

std::span<const std::string_view> solver_names() { return kSolverNames; }

std::unique_ptr<AssignmentSolver> make_solver(std::string_view name) {
  if (name == "sap") return std::make_unique<SapSolver>();
  if (name == "ipopt") return std::make_unique<IpoptSolver>();
  if (name == "simplex") return std::make_unique<SimplexSolver>();
  if (name == "greedy") return std::make_unique<GreedySolver>();
  if (name == "brute") return std::make_unique<BruteForceSolver>();
  std::string known;
  for (const std::string_view solver : kSolverNames) {
    known += known.empty() ? "" : ", ";
    known += solver;
  }
  throw std::invalid_argument("unknown assignment solver '" + std::string(name) +
                              "' (known: " + known + ")");
}

}  // namespace lipbench::allocation
