#pragma once
// JSON form of an assignment problem and of its solution, as `lipbench assign` reads and writes
// them.
//
//   input:  {"weights": [[w, ...], ...], "forbidden": [[false, ...], ...]}
//           rows = robots, columns = skills; "forbidden" (optional) has the same shape and holds
//           booleans (or 0/1); a forbidden pair is stored as weight 0.
//   output: {"assignment": [[robot, skill], ...], "objective": z, "solver": "sap",
//            "solve_ms": t}

#include <string_view>

#include <nlohmann/json.hpp>

#include "planners/allocation/assignment.h"
#include "util/result.h"

namespace lipbench::allocation {

/// Parses the input document. `source` names the input (a file name, or "<stdin>") at the start
/// of every error message, which also names the field: invalid JSON, a missing or unknown field,
/// rows of different lengths, a non-number, a negative or infinite weight, a "forbidden" of
/// another shape, weights whose sum over an assignment could overflow (objective_bound()).
Result<AssignmentProblem> parse_assignment_problem(std::string_view text, std::string_view source);

/// The same, from a parsed document.
Result<AssignmentProblem> assignment_problem_from_json(const nlohmann::json& document,
                                                       std::string_view source);

/// The output document, keys in the order above; `solve_ms` is the solver's own time in
/// milliseconds.
nlohmann::ordered_json assignment_to_json(const Assignment& assignment, std::string_view solver,
                                          double solve_ms);

}  // namespace lipbench::allocation
