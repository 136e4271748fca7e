#include "planners/allocation/baseline_solvers.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace lipbench::allocation {

Result<Assignment> GreedySolver::solve(const AssignmentProblem& problem) {
  const std::size_t skills = problem.skills();
  const std::span<const double> weights = problem.weights();
  candidates_.clear();
  for (std::size_t index = 0; index < weights.size(); ++index) {
    if (weights[index] > 0.0) candidates_.push_back({weights[index], index});
  }
  std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) {
    return a.weight > b.weight || (a.weight == b.weight && a.pair_index < b.pair_index);
  });
  std::vector<char> robot_taken(problem.robots(), 0);
  std::vector<char> skill_taken(skills, 0);
  Assignment assignment;
  const std::size_t limit = std::min(problem.robots(), skills);
  for (const Candidate& candidate : candidates_) {
    if (assignment.pairs.size() == limit) break;
    const std::size_t robot = candidate.pair_index / skills;
    const std::size_t skill = candidate.pair_index % skills;
    if (robot_taken[robot] || skill_taken[skill]) continue;
    robot_taken[robot] = 1;
    skill_taken[skill] = 1;
    assignment.pairs.push_back({robot, skill});
  }
  normalize_assignment(problem, assignment);
  return assignment;
}

double BruteForceSolver::assignment_count(std::size_t robots, std::size_t skills) {
  double total = 0.0;
  double term = 1.0;  // C(N, k) * M! / (M - k)!
  for (std::size_t k = 0; k <= std::min(robots, skills); ++k) {
    total += term;
    term *= double(robots - k) / double(k + 1) * double(skills - k);
  }
  return total;
}

namespace {

// Depth-first enumeration, robot by robot, with the running objective.
class Enumeration {
 public:
  explicit Enumeration(const AssignmentProblem& problem)
      : problem_(problem),
        skill_taken_(problem.skills(), 0),
        current_(problem.robots(), kNone),
        best_(problem.robots(), kNone) {}

  void run() { visit(0, 0.0); }

  Assignment best() const {
    Assignment assignment;
    for (std::size_t robot = 0; robot < best_.size(); ++robot) {
      if (best_[robot] != kNone) assignment.pairs.push_back({robot, best_[robot]});
    }
    assignment.objective = objective_of(problem_, assignment.pairs);
    return assignment;
  }

 private:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  void visit(std::size_t robot, double objective) {
    if (robot == problem_.robots()) {
      if (objective > best_objective_) {
        best_objective_ = objective;
        best_ = current_;
      }
      return;
    }
    const double* weights = problem_.row(robot);
    for (std::size_t skill = 0; skill < problem_.skills(); ++skill) {
      if (skill_taken_[skill] || !(weights[skill] > 0.0)) continue;
      skill_taken_[skill] = 1;
      current_[robot] = skill;
      visit(robot + 1, objective + weights[skill]);
      skill_taken_[skill] = 0;
    }
    current_[robot] = kNone;
    visit(robot + 1, objective);
  }

  const AssignmentProblem& problem_;
  std::vector<char> skill_taken_;
  std::vector<std::size_t> current_;
  std::vector<std::size_t> best_;
  double best_objective_ = -1.0;
};

}  // namespace

Result<Assignment> BruteForceSolver::solve(const AssignmentProblem& problem) {
  const double count = assignment_count(problem.robots(), problem.skills());
  if (count > kMaxAssignments) {
    throw std::invalid_argument(
        "brute: a " + std::to_string(problem.robots()) + "x" + std::to_string(problem.skills()) +
        " problem has too many assignments to enumerate (" + std::to_string(count) + ")");
  }
  Enumeration enumeration(problem);
  enumeration.run();
  return enumeration.best();
}

}  // namespace lipbench::allocation
