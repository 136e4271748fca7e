#pragma once
// A solver-independent choice among tied optimal assignments, so that every exact solver gives
// the same assignment for the same weights (docs/allocator.md, "Ties").

#include "planners/allocation/assignment.h"

namespace lipbench::allocation {

/// Relative tolerance below which two objectives count as equal in canonical_optimum().
inline constexpr double kTieTolerance = 1e-9;

/// The canonical optimal assignment of `problem`: robots in index order, each robot takes the
/// lowest-numbered skill with which an optimal assignment (objective within kTieTolerance,
/// relative, of the optimum) still exists, or no skill when none does. It depends only on the
/// weights and the optimum, never on which optimum `solver` happens to return, as long as
/// `solver` is exact. It re-solves restricted copies of the problem with `solver`, at most
/// robots() * skills() times; the first solve gives the optimum. Errors are the solver's.
Result<Assignment> canonical_optimum(AssignmentSolver& solver, const AssignmentProblem& problem);

}  // namespace lipbench::allocation
