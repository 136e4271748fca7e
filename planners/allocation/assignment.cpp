#include "planners/allocation/assignment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lipbench::allocation {
namespace {

std::string pair_name(std::size_t robot, std::size_t skill) {
  return "(robot " + std::to_string(robot) + ", skill " + std::to_string(skill) + ")";
}

void check_weight_value(double weight, std::size_t robot, std::size_t skill) {
  if (std::isnan(weight)) {
    throw std::invalid_argument("assignment weight " + pair_name(robot, skill) + " is NaN");
  }
  if (std::isinf(weight)) {
    throw std::invalid_argument("assignment weight " + pair_name(robot, skill) + " is infinite");
  }
  if (weight < 0.0) {
    throw std::invalid_argument("assignment weight " + pair_name(robot, skill) + " is negative (" +
                                std::to_string(weight) + ")");
  }
}

}  // namespace

AssignmentProblem::AssignmentProblem(std::size_t robots, std::size_t skills)
    : robots_(robots), skills_(skills), weights_(robots * skills, 0.0) {}

AssignmentProblem::AssignmentProblem(std::size_t robots, std::size_t skills,
                                     std::vector<double> weights)
    : robots_(robots), skills_(skills), weights_(std::move(weights)) {
  if (weights_.size() != robots * skills) {
    throw std::invalid_argument(
        "assignment problem " + std::to_string(robots) + "x" + std::to_string(skills) + " needs " +
        std::to_string(robots * skills) + " weights, got " + std::to_string(weights_.size()));
  }
  for (std::size_t robot = 0; robot < robots; ++robot) {
    for (std::size_t skill = 0; skill < skills; ++skill) {
      check_weight_value(weight(robot, skill), robot, skill);
    }
  }
}

void AssignmentProblem::set_weight(std::size_t robot, std::size_t skill, double weight) {
  if (robot >= robots_ || skill >= skills_) {
    throw std::out_of_range("assignment pair " + pair_name(robot, skill) + " outside a " +
                            std::to_string(robots_) + "x" + std::to_string(skills_) + " problem");
  }
  check_weight_value(weight, robot, skill);
  weights_[robot * skills_ + skill] = weight;
}

void AssignmentProblem::forbid(std::size_t robot, std::size_t skill) {
  set_weight(robot, skill, 0.0);
}

double objective_of(const AssignmentProblem& problem, std::span<const AssignedPair> pairs) {
  double sum = 0.0;
  for (const AssignedPair& pair : pairs) sum += problem.weight(pair.robot, pair.skill);
  return sum;
}

Status<> check_assignment(const AssignmentProblem& problem, const Assignment& assignment) {
  std::vector<char> robot_used(problem.robots(), 0);
  std::vector<char> skill_used(problem.skills(), 0);
  for (std::size_t index = 0; index < assignment.pairs.size(); ++index) {
    const AssignedPair& pair = assignment.pairs[index];
    const std::string where =
        "pair " + std::to_string(index) + " " + pair_name(pair.robot, pair.skill);
    if (pair.robot >= problem.robots() || pair.skill >= problem.skills()) {
      return fail(where + " is outside the problem");
    }
    if (index > 0 && assignment.pairs[index - 1].robot >= pair.robot) {
      return fail(where + " is not in increasing robot order");
    }
    if (robot_used[pair.robot]) return fail(where + ": robot assigned twice");
    if (skill_used[pair.skill]) return fail(where + ": skill assigned twice");
    if (!problem.executable(pair.robot, pair.skill)) {
      return fail(where + " is not executable (weight 0 or forbidden)");
    }
    robot_used[pair.robot] = 1;
    skill_used[pair.skill] = 1;
  }
  const double sum = objective_of(problem, assignment.pairs);
  if (!std::isfinite(assignment.objective)) {
    return fail("objective " + std::to_string(assignment.objective) + " is not finite");
  }
  if (std::abs(sum - assignment.objective) > 1e-9 * std::max(1.0, std::abs(sum))) {
    return fail("objective " + std::to_string(assignment.objective) +
                " differs from the weight sum " + std::to_string(sum));
  }
  return Ok{};
}

double largest_weight(const AssignmentProblem& problem) {
  double largest = 0.0;
  for (const double weight : problem.weights()) largest = std::max(largest, weight);
  return largest;
}

int unit_scale_exponent(double largest) {
  if (!(largest > 0.0)) return 0;
  int exponent = 0;
  std::frexp(largest, &exponent);  // largest = f * 2^exponent with f in [0.5, 1)
  return -exponent;
}

double objective_bound(const AssignmentProblem& problem) {
  std::vector<double> column_maxima(problem.skills(), 0.0);
  double row_sum = 0.0;
  for (std::size_t robot = 0; robot < problem.robots(); ++robot) {
    const double* row = problem.row(robot);
    double row_maximum = 0.0;
    for (std::size_t skill = 0; skill < problem.skills(); ++skill) {
      row_maximum = std::max(row_maximum, row[skill]);
      column_maxima[skill] = std::max(column_maxima[skill], row[skill]);
    }
    row_sum += row_maximum;
  }
  double column_sum = 0.0;
  for (const double maximum : column_maxima) column_sum += maximum;
  return std::min(row_sum, column_sum);
}

void normalize_assignment(const AssignmentProblem& problem, Assignment& assignment) {
  std::erase_if(assignment.pairs, [&](const AssignedPair& pair) {
    return !problem.executable(pair.robot, pair.skill);
  });
  std::sort(assignment.pairs.begin(), assignment.pairs.end(),
            [](const AssignedPair& a, const AssignedPair& b) { return a.robot < b.robot; });
  assignment.objective = objective_of(problem, assignment.pairs);
}

}  // namespace lipbench::allocation
