#pragma once
// The two LP solvers of the relaxation (see lp_relaxation.h): `ipopt` (interior point, as the
// LiP-LLM paper's "linear programming assignment problem") and `simplex` (GLPK).

#include <cstddef>
#include <memory>
#include <string>

#include "planners/allocation/assignment.h"
#include "planners/allocation/sap_solver.h"

namespace lipbench::allocation {

/// `simplex`: the relaxation solved with GLPK's primal simplex (glp_simplex, messages off).
/// The constraint matrix is totally unimodular, so the optimal vertex it returns is integral;
/// the vertex is still passed through round_lp_solution(), which checks it.
class SimplexSolver final : public AssignmentSolver {
 public:
  /// Problems with more executable pairs than this are refused with an error: GLPK aborts the
  /// process (glp_alloc) when it runs out of memory, and solves of this size already take
  /// tens of seconds where `sap` needs milliseconds.
  static constexpr std::size_t kMaxVariables = 1'000'000;

  std::string_view name() const override { return "simplex"; }
  bool exact() const override { return true; }
  /// Fails when GLPK does not report an optimal solution or the check fails.
  Result<Assignment> solve(const AssignmentProblem& problem) override;

 private:
  SapSolver rounding_;
};

/// An Ipopt ApplicationReturnStatus in words, with its number: "the iteration limit was
/// reached (Ipopt status -1)".
std::string describe_ipopt_status(int status);

/// Settings of the Ipopt solve.
struct IpoptSettings {
  double tolerance = 1e-8;          // Ipopt `tol` (scaled NLP error)
  int max_iterations = 3000;        // Ipopt `max_iter`
  double support_threshold = 1e-6;  // x above this is in the support that is rounded
  double check_tolerance = 1e-6;    // relative gap allowed between rounding and dual bound
};

/// `ipopt`: the relaxation solved with Ipopt's interior-point method (print_level 0, MUMPS with
/// AMD ordering). When optima tie, Ipopt converges towards the analytic centre of the optimal
/// face and x is fractional (0.5 everywhere on an all-equal 2x2); round_lp_solution() turns the
/// support of x into an exact assignment and checks its objective against the upper bound that
/// Ipopt's constraint multipliers certify (a feasible point of the dual LP), so a returned
/// assignment is optimal within check_tolerance.
class IpoptSolver final : public AssignmentSolver {
 public:
  /// Problems with more executable pairs than this are refused with an error (the KKT
  /// factorisation's memory and time grow beyond what a benchmark run can afford).
  static constexpr std::size_t kMaxVariables = 1'000'000;

  explicit IpoptSolver(IpoptSettings settings = {});
  ~IpoptSolver() override;
  std::string_view name() const override { return "ipopt"; }
  bool exact() const override { return true; }
  /// Fails when Ipopt does not converge or the rounded assignment misses the LP value.
  Result<Assignment> solve(const AssignmentProblem& problem) override;

 private:
  struct Application;
  IpoptSettings settings_;
  std::unique_ptr<Application> application_;
  SapSolver rounding_;
};

}  // namespace lipbench::allocation
