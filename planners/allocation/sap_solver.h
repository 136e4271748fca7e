#pragma once
// `sap`: the exact shortest-augmenting-path solver (Jonker-Volgenant family), the default.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "planners/allocation/assignment.h"

namespace lipbench::allocation {

/// Buffers reused by SapSolver between calls: O(N + M) doubles and indices, plus an N x M
/// transposed copy of the weights when there are more robots than skills. They grow to the
/// largest problem seen and are never shrunk.
struct SapWorkspace {
  std::vector<double> scaled;                 // weights times 2^k, when they are huge or tiny
  std::vector<double> transposed;             // weights with rows = skills, when robots > skills
  std::vector<double> column_dual;            // v_j of the min-cost form c = -w, one per column
  std::vector<double> distance;               // Dijkstra distances, one per column
  std::vector<double> free_penalty;           // 0 for an unmatched column, +inf for a matched one
  std::vector<std::int64_t> predecessor;      // row before each column on the shortest path tree
  std::vector<std::int64_t> row_of_column;    // matched row of each column, or -1
  std::vector<std::int64_t> column_of_row;    // matched column of each row, or -1
  std::vector<std::int64_t> free_rows;        // rows left for the augmentation phase
  std::vector<std::int64_t> match_count;      // columns whose minimum lies in each row
  std::vector<std::int64_t> scanned_columns;  // columns scanned by the current search
  std::vector<double> scanned_distance;       // their distances when scanned
  std::vector<double> scanned_dual;           // their duals before the search
};

/// Exact solver: Jonker-Volgenant initialisation (column reduction and reduction transfer on
/// square problems, augmenting row reduction on all) followed by Dijkstra shortest augmenting
/// paths with dual prices, on the rectangular problem directly (it transposes internally so
/// that rows <= columns). It maximizes over assignments that match every row of the smaller
/// side, which with weights >= 0 is the same optimum as problem (3); zero-weight pairs are then
/// dropped. O(N M min(N, M)) worst case, O(N + M) extra memory when N <= M.
///
/// Range: the reduced costs are differences of weights and duals, which overflow for weights
/// near the largest double and lose subnormal weights. When the largest weight lies outside
/// [2^-500, 2^500] the solver works on a copy scaled by a power of two that brings it into
/// [0.5, 1) (exact, see unit_scale_exponent()); the objective is summed from the original
/// weights.
///
/// Determinism: the result depends only on the weights. Rows are processed in index order;
/// among columns at equal reduced cost or distance the lowest index is taken, except that an
/// unmatched column is preferred where the search can end. Among tied optimal assignments the
/// one returned is therefore fixed for a given matrix, but it is not characterised further
/// (for example not necessarily the lexicographically smallest).
class SapSolver final : public AssignmentSolver {
 public:
  std::string_view name() const override { return "sap"; }
  bool exact() const override { return true; }
  Result<Assignment> solve(const AssignmentProblem& problem) override;

  /// solve() without the Result wrapper, reusing the storage of `out` (no allocation once the
  /// workspace and `out` have reached the problem's size). Never fails.
  void solve_into(const AssignmentProblem& problem, Assignment& out);

 private:
  SapWorkspace workspace_;
};

}  // namespace lipbench::allocation
