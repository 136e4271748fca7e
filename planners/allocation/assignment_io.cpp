#include "planners/allocation/assignment_io.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace lipbench::allocation {
namespace {

std::string hint_for_parse_error(std::string_view text, std::size_t byte) {
  const std::size_t start = byte >= 4 ? byte - 4 : 0;
  const std::string_view near = text.substr(std::min(start, text.size()), 16);
  if (near.find("NaN") != std::string_view::npos || near.find("nan") != std::string_view::npos) {
    return " (NaN is not a valid weight: weights must be finite numbers >= 0)";
  }
  if (near.find("Inf") != std::string_view::npos || near.find("inf") != std::string_view::npos) {
    return " (infinite weights are not allowed: weights must be finite numbers >= 0)";
  }
  return "";
}

// Checks that field `name` is an array of arrays of `columns` entries each; with
// `columns_from_first_row` the first row sets `columns`.
Status<> check_matrix_shape(const nlohmann::json& matrix, std::string_view source,
                            std::string_view name, bool columns_from_first_row,
                            std::size_t& columns) {
  if (!matrix.is_array()) {
    return fail(
        fmt::format("{}: field \"{}\" must be an array of rows (one per robot)", source, name));
  }
  for (std::size_t row = 0; row < matrix.size(); ++row) {
    if (!matrix[row].is_array()) {
      return fail(
          fmt::format("{}: {}[{}] must be an array (one entry per skill)", source, name, row));
    }
    if (row == 0 && columns_from_first_row) columns = matrix[row].size();
    if (matrix[row].size() != columns) {
      return fail(fmt::format(
          "{}: {}[{}] has {} entries but weights[0] has {} (every row must have one entry per "
          "skill)",
          source, name, row, matrix[row].size(), columns));
    }
  }
  return Ok{};
}

}  // namespace

Result<AssignmentProblem> assignment_problem_from_json(const nlohmann::json& document,
                                                       std::string_view source) {
  if (!document.is_object()) {
    return fail(fmt::format("{}: expected a JSON object with a \"weights\" field", source));
  }
  for (const auto& [key, value] : document.items()) {
    if (key != "weights" && key != "forbidden") {
      return fail(fmt::format(
          "{}: unknown field \"{}\" (expected \"weights\" and optionally \"forbidden\")", source,
          key));
    }
  }
  if (!document.contains("weights")) {
    return fail(fmt::format("{}: missing field \"weights\"", source));
  }
  const nlohmann::json& weights = document["weights"];
  std::size_t skills = 0;
  if (Status<> shape = check_matrix_shape(weights, source, "weights", true, skills); !shape) {
    return fail(shape.error().message);
  }
  const std::size_t robots = weights.size();
  std::vector<double> values;
  values.reserve(robots * skills);
  for (std::size_t robot = 0; robot < robots; ++robot) {
    for (std::size_t skill = 0; skill < skills; ++skill) {
      const nlohmann::json& entry = weights[robot][skill];
      if (!entry.is_number()) {
        return fail(fmt::format("{}: weights[{}][{}] must be a number, got {}", source, robot,
                                skill, entry.dump()));
      }
      const double weight = entry.get<double>();
      if (std::isnan(weight)) {
        return fail(fmt::format("{}: weights[{}][{}] is NaN", source, robot, skill));
      }
      if (std::isinf(weight)) {
        return fail(fmt::format("{}: weights[{}][{}] is infinite", source, robot, skill));
      }
      if (weight < 0.0) {
        return fail(fmt::format("{}: weights[{}][{}] is negative ({}); weights must be >= 0",
                                source, robot, skill, weight));
      }
      values.push_back(weight);
    }
  }
  if (document.contains("forbidden")) {
    const nlohmann::json& forbidden = document["forbidden"];
    if (forbidden.is_array() && forbidden.size() != robots) {
      return fail(fmt::format("{}: field \"forbidden\" has {} rows but \"weights\" has {}", source,
                              forbidden.size(), robots));
    }
    if (Status<> shape = check_matrix_shape(forbidden, source, "forbidden", false, skills);
        !shape) {
      return fail(shape.error().message);
    }
    for (std::size_t robot = 0; robot < robots; ++robot) {
      for (std::size_t skill = 0; skill < skills; ++skill) {
        const nlohmann::json& entry = forbidden[robot][skill];
        bool is_forbidden = false;
        if (entry.is_boolean()) {
          is_forbidden = entry.get<bool>();
        } else if (entry.is_number_integer() && (entry == 0 || entry == 1)) {
          is_forbidden = entry == 1;
        } else {
          return fail(fmt::format("{}: forbidden[{}][{}] must be true or false (or 0 or 1), got {}",
                                  source, robot, skill, entry.dump()));
        }
        if (is_forbidden) values[robot * skills + skill] = 0.0;
      }
    }
  }
  AssignmentProblem problem(robots, skills, std::move(values));
  if (const double bound = objective_bound(problem); !std::isfinite(bound)) {
    return fail(fmt::format(
        "{}: the weights are too large: an assignment's objective (the sum of its weights) could "
        "exceed the largest double ({:.3g}); scale the weights down",
        source, std::numeric_limits<double>::max()));
  }
  return problem;
}

Result<AssignmentProblem> parse_assignment_problem(std::string_view text, std::string_view source) {
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& error) {
    return fail(fmt::format("{}: invalid JSON: {}{}", source, error.what(),
                            hint_for_parse_error(text, error.byte)));
  } catch (const nlohmann::json::exception& error) {
    return fail(fmt::format("{}: invalid JSON: {} (weights must be finite numbers >= 0)", source,
                            error.what()));
  }
  return assignment_problem_from_json(document, source);
}

nlohmann::ordered_json assignment_to_json(const Assignment& assignment, std::string_view solver,
                                          double solve_ms) {
  nlohmann::ordered_json pairs = nlohmann::ordered_json::array();
  for (const AssignedPair& pair : assignment.pairs) pairs.push_back({pair.robot, pair.skill});
  return {{"assignment", std::move(pairs)},
          {"objective", assignment.objective},
          {"solver", std::string(solver)},
          {"solve_ms", solve_ms}};
}

}  // namespace lipbench::allocation
