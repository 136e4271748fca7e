#include "planners/allocation/tie_break.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace lipbench::allocation {

Result<Assignment> canonical_optimum(AssignmentSolver& solver, const AssignmentProblem& problem) {
  auto first = solver.solve(problem);
  if (!first) return first;
  const double optimum = first->objective;
  const double tolerance = kTieTolerance * std::max(1.0, std::abs(optimum));
  // `fixed` holds the decisions so far: a decided robot keeps only its chosen pair (or none), and
  // a taken skill is forbidden to every other robot.
  AssignmentProblem fixed = problem;
  Assignment canonical;
  for (std::size_t robot = 0; robot < problem.robots(); ++robot) {
    std::optional<std::size_t> chosen;
    for (std::size_t skill = 0; skill < problem.skills() && !chosen; ++skill) {
      if (!fixed.executable(robot, skill)) continue;
      AssignmentProblem trial = fixed;
      for (std::size_t k = 0; k < problem.skills(); ++k) {
        if (k != skill) trial.forbid(robot, k);
      }
      for (std::size_t j = 0; j < problem.robots(); ++j) {
        if (j != robot) trial.forbid(j, skill);
      }
      auto solved = solver.solve(trial);
      if (!solved) return solved;
      const bool uses_pair = std::any_of(solved->pairs.begin(), solved->pairs.end(),
                                         [&](const AssignedPair& p) { return p.robot == robot; });
      // Without the pair the restricted optimum is at most the rest, so it must be used to tie.
      if (uses_pair && solved->objective >= optimum - tolerance) {
        chosen = skill;
        fixed = std::move(trial);
      }
    }
    if (chosen) {
      canonical.pairs.push_back({robot, *chosen});
    } else {
      for (std::size_t k = 0; k < problem.skills(); ++k) fixed.forbid(robot, k);
    }
  }
  normalize_assignment(problem, canonical);
  return canonical;
}

}  // namespace lipbench::allocation
