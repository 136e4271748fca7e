#pragma once
// The linear-programming relaxation of problem (3), shared by the `ipopt` and `simplex`
// solvers, and the rounding of an LP solution to a checked assignment.
//
//   maximize   sum_{(j,k) executable} w_jk x_jk
//   subject to sum_k x_jk <= 1 for every robot j,  sum_j x_jk <= 1 for every skill k,
//              0 <= x_jk <= 1.
//
// Only executable pairs (w_jk > 0) become variables: a zero-weight variable adds nothing to the
// objective, so leaving it out changes neither the optimum nor its value. Robots and skills
// without an executable pair get no constraint row.

#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "planners/allocation/assignment.h"
#include "planners/allocation/sap_solver.h"

namespace lipbench::allocation {

/// The LP above in coordinate form: one variable per executable pair, one constraint row per
/// robot or skill that has at least one executable pair.
struct AssignmentLp {
  std::vector<AssignedPair> variables;  // row-major order of the pairs
  std::vector<double> objective;        // 2^scale_exponent * w of each variable
  int scale_exponent = 0;               // brings the largest objective coefficient into [0.5, 1)
  std::size_t robot_rows = 0;           // constraint rows 0 .. robot_rows-1 are robots
  std::size_t skill_rows = 0;           // rows robot_rows .. robot_rows+skill_rows-1 are skills
  std::vector<std::size_t> robot_row;   // variable -> its robot's constraint row
  std::vector<std::size_t> skill_row;   // variable -> its skill's constraint row
};

/// Builds the LP of `problem`. The objective is scaled by a power of two (exact, see
/// unit_scale_exponent()) so that the solvers' absolute tolerances mean the same for weights of
/// every magnitude, subnormal ones included.
AssignmentLp build_assignment_lp(const AssignmentProblem& problem);

/// Rounds an LP solution and checks it. `values` holds x for each variable of `lp`, and
/// `lp_bound` the LP's optimal value or a certified upper bound on it (a dual objective), in
/// the units of the weights (unscaled). The
/// pairs with x > support_threshold form the support; the exact solver `sap` then finds a
/// maximum-weight assignment using only those pairs. When x lies in the optimal face (a vertex,
/// or near the analytic centre of the face as an interior-point method returns on ties) the
/// support contains an optimal assignment, so the rounded objective equals the LP optimum. The
/// check fails, with an error naming `solver_name`, when the rounded objective differs from
/// `lp_bound` by more than tolerance * max(1, |lp_bound|), both measured in the LP's scaled
/// units (where the largest weight lies in [0.5, 1)).
Result<Assignment> round_lp_solution(const AssignmentProblem& problem, const AssignmentLp& lp,
                                     std::span<const double> values, double lp_bound,
                                     double support_threshold, double tolerance,
                                     std::string_view solver_name, SapSolver& rounding_solver);

}  // namespace lipbench::allocation
