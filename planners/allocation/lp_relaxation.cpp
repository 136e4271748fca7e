#include "planners/allocation/lp_relaxation.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace lipbench::allocation {

AssignmentLp build_assignment_lp(const AssignmentProblem& problem) {
  AssignmentLp lp;
  lp.scale_exponent = unit_scale_exponent(largest_weight(problem));
  constexpr std::size_t kNoRow = static_cast<std::size_t>(-1);
  std::vector<std::size_t> robot_row(problem.robots(), kNoRow);
  std::vector<std::size_t> skill_row(problem.skills(), kNoRow);
  for (std::size_t robot = 0; robot < problem.robots(); ++robot) {
    for (std::size_t skill = 0; skill < problem.skills(); ++skill) {
      if (!problem.executable(robot, skill)) continue;
      if (robot_row[robot] == kNoRow) robot_row[robot] = lp.robot_rows++;
      if (skill_row[skill] == kNoRow) skill_row[skill] = 0;
      lp.variables.push_back({robot, skill});
      lp.objective.push_back(std::ldexp(problem.weight(robot, skill), lp.scale_exponent));
    }
  }
  for (std::size_t skill = 0; skill < problem.skills(); ++skill) {
    if (skill_row[skill] != kNoRow) skill_row[skill] = lp.robot_rows + lp.skill_rows++;
  }
  lp.robot_row.reserve(lp.variables.size());
  lp.skill_row.reserve(lp.variables.size());
  for (const AssignedPair& pair : lp.variables) {
    lp.robot_row.push_back(robot_row[pair.robot]);
    lp.skill_row.push_back(skill_row[pair.skill]);
  }
  return lp;
}

Result<Assignment> round_lp_solution(const AssignmentProblem& problem, const AssignmentLp& lp,
                                     std::span<const double> values, double lp_bound,
                                     double support_threshold, double tolerance,
                                     std::string_view solver_name, SapSolver& rounding_solver) {
  AssignmentProblem support(problem.robots(), problem.skills());
  for (std::size_t v = 0; v < lp.variables.size(); ++v) {
    if (values[v] > support_threshold) {
      const AssignedPair& pair = lp.variables[v];
      support.set_weight(pair.robot, pair.skill, problem.weight(pair.robot, pair.skill));
    }
  }
  Assignment assignment;
  rounding_solver.solve_into(support, assignment);
  // Compared in the LP's scaled units, where the largest weight lies in [0.5, 1), so that the
  // tolerance means the same for weights of every magnitude.
  const double gap = std::abs(assignment.objective - lp_bound);
  const double scaled_gap = std::ldexp(gap, lp.scale_exponent);
  const double scaled_bound = std::ldexp(lp_bound, lp.scale_exponent);
  if (!(scaled_gap <= tolerance * std::max(1.0, std::abs(scaled_bound)))) {
    return fail(fmt::format(
        "{}: the assignment rounded from the LP solution has objective {}, the LP bound is {} "
        "(difference {:.3g} times the largest weight, above the relative tolerance {:.3g})",
        solver_name, assignment.objective, lp_bound, scaled_gap, tolerance));
  }
  return assignment;
}

}  // namespace lipbench::allocation
