#pragma once
// `greedy` (highest weight first, not exact) and `brute` (enumeration, exact, small sizes).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "planners/allocation/assignment.h"

namespace lipbench::allocation {

/// Baseline: takes the executable pairs in order of decreasing weight (ties by robot, then
/// skill index) and keeps each whose robot and skill are both still free. Its objective is at
/// least half the optimum and never above it. O(NM log NM) time, O(NM) memory.
class GreedySolver final : public AssignmentSolver {
 public:
  std::string_view name() const override { return "greedy"; }
  bool exact() const override { return false; }
  Result<Assignment> solve(const AssignmentProblem& problem) override;

 private:
  struct Candidate {
    double weight;
    std::uint64_t pair_index;  // robot * skills + skill
  };
  std::vector<Candidate> candidates_;
};

/// Reference for tests: enumerates every assignment of executable pairs, robot by robot (each
/// robot takes skill 0, 1, ... or none, in that order) and keeps the first one with the largest
/// objective, i.e. the lexicographically smallest optimum in that order.
class BruteForceSolver final : public AssignmentSolver {
 public:
  /// Problems whose complete-graph assignment count exceeds this are refused.
  static constexpr double kMaxAssignments = 5e8;

  std::string_view name() const override { return "brute"; }
  bool exact() const override { return true; }
  /// Throws std::invalid_argument when the problem has more than kMaxAssignments
  /// assignments (see assignment_count()).
  Result<Assignment> solve(const AssignmentProblem& problem) override;

  /// The number of assignments (matchings, the empty one included) of a complete
  /// robots x skills bipartite graph: sum over k of C(N, k) * M! / (M - k)!.
  static double assignment_count(std::size_t robots, std::size_t skills);
};

}  // namespace lipbench::allocation
