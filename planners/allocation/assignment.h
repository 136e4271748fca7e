#pragma once
// The assignment problem (3) of the LiP-LLM paper and the interface shared by its solvers.
//
// N robots x M skills with weights w_jk >= 0; maximize sum w_jk x_jk over x_jk in {0, 1} with at
// most one skill per robot and at most one robot per skill. A pair with weight 0 (a forbidden
// pair is stored as weight 0) is not executable and never appears in a solution.

#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "util/result.h"

namespace lipbench::allocation {

/// One robot-skill pair of an assignment: 0-based row (robot) and column (skill) indices.
struct AssignedPair {
  std::size_t robot = 0;
  std::size_t skill = 0;
  friend bool operator==(const AssignedPair&, const AssignedPair&) = default;
};

/// A dense `robots` x `skills` weight matrix, stored row-major (row = robot). Invariant: every
/// weight is finite and >= 0. A pair is executable exactly when its weight is > 0.
class AssignmentProblem {
 public:
  /// The empty problem: no robots, no skills.
  AssignmentProblem() = default;
  /// `robots` x `skills` pairs, none executable (all weights 0).
  AssignmentProblem(std::size_t robots, std::size_t skills);
  /// Takes `weights` row-major; throws std::invalid_argument when its size is not
  /// robots * skills or a weight is NaN, infinite or negative (the message names the pair).
  AssignmentProblem(std::size_t robots, std::size_t skills, std::vector<double> weights);

  /// Number of robots N (rows).
  std::size_t robots() const { return robots_; }
  /// Number of skills M (columns).
  std::size_t skills() const { return skills_; }

  /// The weight of a pair (0 for a forbidden pair). Indices are not range-checked.
  double weight(std::size_t robot, std::size_t skill) const {
    return weights_[robot * skills_ + skill];
  }
  /// True when the pair may be assigned (weight > 0).
  bool executable(std::size_t robot, std::size_t skill) const { return weight(robot, skill) > 0.0; }
  /// Sets one weight; throws std::out_of_range for a bad index and std::invalid_argument for a
  /// NaN, infinite or negative weight.
  void set_weight(std::size_t robot, std::size_t skill, double weight);
  /// Makes a pair non-executable (its weight becomes 0); a later set_weight may allow it again.
  void forbid(std::size_t robot, std::size_t skill);

  /// All weights, row-major, robots() * skills() values.
  std::span<const double> weights() const { return weights_; }
  /// The `skills()` weights of one robot.
  const double* row(std::size_t robot) const { return weights_.data() + robot * skills_; }

 private:
  std::size_t robots_ = 0;
  std::size_t skills_ = 0;
  std::vector<double> weights_;
};

/// A solution: executable pairs in increasing robot order, and the sum of their weights.
struct Assignment {
  std::vector<AssignedPair> pairs;
  double objective = 0.0;
};

/// The sum of the weights of `pairs` (added in the order given).
double objective_of(const AssignmentProblem& problem, std::span<const AssignedPair> pairs);

/// Checks that `assignment` is valid for `problem`: indices in range, no robot or skill twice,
/// only executable pairs, pairs sorted by robot, and `objective` finite and equal to the pairs'
/// weight sum (within 1e-9 relative). The error names the first violation.
Status<> check_assignment(const AssignmentProblem& problem, const Assignment& assignment);

/// The largest weight of `problem`; 0 for a problem without executable pairs.
double largest_weight(const AssignmentProblem& problem);

/// The exponent k for which 2^k * `largest` (a weight > 0) lies in [0.5, 1); 0 for 0. Scaling a
/// weight with std::ldexp(weight, k) is exact unless the product falls below the smallest normal
/// double (2.2e-308), i.e. unless the weight is more than 2^1021 times smaller than `largest`.
/// k can exceed 1023 (a subnormal `largest`), so it is an exponent, not a factor.
int unit_scale_exponent(double largest);

/// An upper bound on the objective of every assignment of `problem`: the smaller of the sum of
/// the row maxima and the sum of the column maxima. +infinity when both sums exceed the largest
/// double (1.8e308), i.e. when an assignment's objective might not be representable.
double objective_bound(const AssignmentProblem& problem);

/// Sorts pairs by robot, drops non-executable ones and recomputes the objective.
void normalize_assignment(const AssignmentProblem& problem, Assignment& assignment);

/// The common interface of the solvers. A solver object keeps workspace between calls, so it
/// is cheap to call repeatedly but must not be shared between threads without locking.
class AssignmentSolver {
 public:
  virtual ~AssignmentSolver() = default;
  /// The name used on the command line (`sap`, `ipopt`, ...).
  virtual std::string_view name() const = 0;
  /// True when the solver always returns an optimal assignment.
  virtual bool exact() const = 0;
  /// Solves `problem`. The error case is an expected numerical failure of an LP solver (no
  /// convergence, a rounding that does not reach the LP value); exact combinatorial solvers
  /// never fail. Every returned assignment passes check_assignment().
  virtual Result<Assignment> solve(const AssignmentProblem& problem) = 0;
};

}  // namespace lipbench::allocation
