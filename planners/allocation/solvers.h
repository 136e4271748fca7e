#pragma once
// Solvers by name, for the command line and the benchmarks.

#include <memory>
#include <span>
#include <string_view>

#include "planners/allocation/assignment.h"

namespace lipbench::allocation {

/// The solver names in the order they are documented: sap (the default), ipopt, simplex,
/// greedy, brute.
std::span<const std::string_view> solver_names();

/// A new solver by name; throws std::invalid_argument naming the known solvers otherwise.
std::unique_ptr<AssignmentSolver> make_solver(std::string_view name);

}  // namespace lipbench::allocation
