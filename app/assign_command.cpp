// `lipbench assign`: solves one assignment problem (3) given as a JSON weight matrix and prints
// the assignment as one JSON object.

#include <unistd.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "app/commands.h"
#include "planners/allocation/assignment_io.h"
#include "planners/allocation/solvers.h"
#include "util/text_file.h"

namespace lipbench::app {

namespace {

struct AssignOptions {
  std::string solver = "sap";
  std::string input = "-";
};

std::string read_input(const std::string& input) {
  Result<std::string> text =
      input == "-" ? read_bounded(STDIN_FILENO, "<stdin>") : read_text_file(input);
  if (!text) throw std::runtime_error(text.error().message);
  return std::move(*text);
}

}  // namespace

void add_assign_command(CLI::App& program) {
  auto options = std::make_shared<AssignOptions>();
  CLI::App* cmd = program.add_subcommand(
      "assign",
      "Solve the paper's assignment problem (3) on a weight matrix (JSON, rows = robots)");
  std::vector<std::string> names;
  for (const std::string_view name : allocation::solver_names()) names.emplace_back(name);
  cmd->add_option("--solver", options->solver, "Assignment solver")
      ->check(CLI::IsMember(names))
      ->capture_default_str();
  cmd->add_option("--input", options->input,
                  "Problem file {\"weights\": [[...], ...], \"forbidden\": [[...], ...]}, or - "
                  "for standard input")
      ->capture_default_str();
  cmd->callback([options] {
    const std::string source = options->input == "-" ? "<stdin>" : options->input;
    const Result<allocation::AssignmentProblem> problem =
        allocation::parse_assignment_problem(read_input(options->input), source);
    if (!problem) throw std::runtime_error(problem.error().message);
    const std::unique_ptr<allocation::AssignmentSolver> solver =
        allocation::make_solver(options->solver);
    const auto start = std::chrono::steady_clock::now();
    const Result<allocation::Assignment> assignment = solver->solve(*problem);
    const double solve_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (!assignment) throw std::runtime_error(source + ": " + assignment.error().message);
    std::cout << allocation::assignment_to_json(*assignment, solver->name(), solve_ms).dump()
              << "\n";
  });
}

}  // namespace lipbench::app
