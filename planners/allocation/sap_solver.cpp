#include "planners/allocation/sap_solver.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

// The solver works in the min-cost form c_ij = -w_ij with column duals v_j (Jonker and
// Volgenant 1987); the weights are read directly, never negated into a copy. Row duals are
// implicit: u_i = c_{i,col(i)} - v_{col(i)} for a matched row. Invariants between phases:
//   * every matched row's reduced costs c_ij - v_j are minimal at its own column;
//   * an unmatched column has v_j = 0 when rows < columns (rectangular optimality);
// and the Dijkstra search of one free row finds the nearest unmatched column in reduced costs.
//
// The row scans are the hot loops. They are written with GCC vector extensions (8 doubles)
// and compiled three times (AVX-512, AVX2, baseline x86-64) with `target_clones`, the loader
// picking the best one for the CPU. Every clone performs the same IEEE operations in the same
// order per element and resolves ties by column index, so all give the same result.

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#define LIPBENCH_SAP_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define LIPBENCH_SAP_CLONES
#endif

// The vector helpers below are always inlined into their callers, so the note that passing
// 64-byte vectors by value has a different ABI without AVX-512 does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace lipbench::allocation {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Weights whose largest lies within 2^+-500 are used as given: sums and differences of a few
// thousand of them stay far from overflow and from the subnormal range.
constexpr int kLargestUnscaledExponent = 500;
constexpr std::size_t kLanes = 8;
using Doubles = double __attribute__((vector_size(kLanes * sizeof(double))));
using Indices = std::int64_t __attribute__((vector_size(kLanes * sizeof(std::int64_t))));

template <typename Vector, typename Element>
[[gnu::always_inline]] inline Vector load(const Element* source) {
  Vector value;
  std::memcpy(&value, source, sizeof value);
  return value;
}

template <typename Vector, typename Element>
[[gnu::always_inline]] inline void store(Element* target, const Vector& value) {
  std::memcpy(target, &value, sizeof value);
}

// The smallest distance over the unscanned columns after a row scan (lowest index on ties),
// and the smallest distance over the unmatched ones.
struct ScanMinimum {
  double lowest = kInfinity;
  std::int64_t column = -1;
  double lowest_free = kInfinity;
};

// One Dijkstra step: the row `row` of the weights is scanned and, for every column,
// r = offset - w_j - v_j becomes the column's distance when it is smaller (always, for the first
// row of a search). Scanned columns carry v_j = -inf and distance +inf so that they never
// change and never count as the minimum.
template <bool kFirstRow>
[[gnu::always_inline]] inline ScanMinimum scan_row_impl(const double* weights, const double* dual,
                                                        const double* free_penalty,
                                                        double* distance, std::int64_t* predecessor,
                                                        std::size_t columns, double offset,
                                                        std::int64_t row) {
  const Doubles offsets = Doubles{} + offset;
  const Indices rows = Indices{} + row;
  const Indices step = Indices{} + static_cast<std::int64_t>(kLanes);
  Doubles best = Doubles{} + kInfinity;
  Doubles best_free = Doubles{} + kInfinity;
  Indices best_column = Indices{};
  Indices column = {0, 1, 2, 3, 4, 5, 6, 7};
  std::size_t j = 0;
  for (; j + kLanes <= columns; j += kLanes) {
    const Doubles reduced = offsets - load<Doubles>(weights + j) - load<Doubles>(dual + j);
    Doubles current;
    if constexpr (kFirstRow) {
      current = reduced;
      store(predecessor + j, rows);
    } else {
      const Doubles previous = load<Doubles>(distance + j);
      const auto better = reduced < previous;
      current = better ? reduced : previous;
      store(predecessor + j, better ? rows : load<Indices>(predecessor + j));
    }
    store(distance + j, current);
    const auto lower = current < best;
    best = lower ? current : best;
    best_column = lower ? column : best_column;
    const Doubles free_distance = current + load<Doubles>(free_penalty + j);
    best_free = free_distance < best_free ? free_distance : best_free;
    column += step;
  }
  ScanMinimum result;
  for (std::size_t lane = 0; lane < kLanes; ++lane) {
    if (best[lane] < result.lowest ||
        (best[lane] == result.lowest && best_column[lane] < result.column)) {
      result.lowest = best[lane];
      result.column = best_column[lane];
    }
    result.lowest_free = std::min(result.lowest_free, best_free[lane]);
  }
  for (; j < columns; ++j) {
    const double reduced = offset - weights[j] - dual[j];
    if (kFirstRow || reduced < distance[j]) {
      distance[j] = reduced;
      predecessor[j] = row;
    }
    if (distance[j] < result.lowest) {
      result.lowest = distance[j];
      result.column = static_cast<std::int64_t>(j);
    }
    result.lowest_free = std::min(result.lowest_free, distance[j] + free_penalty[j]);
  }
  return result;
}

LIPBENCH_SAP_CLONES ScanMinimum scan_first_row(const double* weights, const double* dual,
                                               const double* free_penalty, double* distance,
                                               std::int64_t* predecessor, std::size_t columns,
                                               std::int64_t row) {
  return scan_row_impl<true>(weights, dual, free_penalty, distance, predecessor, columns, 0.0, row);
}

LIPBENCH_SAP_CLONES ScanMinimum scan_next_row(const double* weights, const double* dual,
                                              const double* free_penalty, double* distance,
                                              std::int64_t* predecessor, std::size_t columns,
                                              double offset, std::int64_t row) {
  return scan_row_impl<false>(weights, dual, free_penalty, distance, predecessor, columns, offset,
                              row);
}

// The two smallest reduced costs -w_j - v_j of a row, each with the lowest column index among
// equal values (the second excludes the first column). Needs at least two columns.
struct TwoSmallest {
  double first = kInfinity;
  std::int64_t first_column = -1;
  double second = kInfinity;
  std::int64_t second_column = -1;
};

LIPBENCH_SAP_CLONES TwoSmallest two_smallest_reduced_costs(const double* weights,
                                                           const double* dual,
                                                           std::size_t columns) {
  if (columns < 2 * kLanes) {
    // Short rows (the paper's sizes): a plain scan beats the lane merge below.
    TwoSmallest result;
    for (std::size_t j = 0; j < columns; ++j) {
      const double reduced = -weights[j] - dual[j];
      if (reduced < result.first) {
        result.second = result.first;
        result.second_column = result.first_column;
        result.first = reduced;
        result.first_column = static_cast<std::int64_t>(j);
      } else if (reduced < result.second) {
        result.second = reduced;
        result.second_column = static_cast<std::int64_t>(j);
      }
    }
    return result;
  }
  const Indices step = Indices{} + static_cast<std::int64_t>(kLanes);
  Doubles first = Doubles{} + kInfinity;
  Doubles second = Doubles{} + kInfinity;
  Indices first_column = Indices{} - 1;
  Indices second_column = Indices{} - 1;
  Indices column = {0, 1, 2, 3, 4, 5, 6, 7};
  std::size_t j = 0;
  for (; j + kLanes <= columns; j += kLanes) {
    const Doubles reduced = Doubles{} - load<Doubles>(weights + j) - load<Doubles>(dual + j);
    const auto below_first = reduced < first;
    const auto below_second = reduced < second;
    second = below_first ? first : (below_second ? reduced : second);
    second_column = below_first ? first_column : (below_second ? column : second_column);
    first = below_first ? reduced : first;
    first_column = below_first ? column : first_column;
    column += step;
  }
  TwoSmallest result;
  auto offer = [&result](double value, std::int64_t index) {
    if (index < 0) return;
    const bool before_first =
        value < result.first || (value == result.first && index < result.first_column);
    if (before_first) {
      result.second = result.first;
      result.second_column = result.first_column;
      result.first = value;
      result.first_column = index;
    } else if (value < result.second ||
               (value == result.second &&
                (result.second_column < 0 || index < result.second_column))) {
      result.second = value;
      result.second_column = index;
    }
  };
  for (std::size_t lane = 0; lane < kLanes; ++lane) {
    offer(first[lane], first_column[lane]);
    offer(second[lane], second_column[lane]);
  }
  for (; j < columns; ++j) offer(-weights[j] - dual[j], static_cast<std::int64_t>(j));
  return result;
}

// v_j = min_i -w_ij and the lowest row attaining it, for every column (square problems).
LIPBENCH_SAP_CLONES void column_minima(const double* weights, std::size_t rows, std::size_t columns,
                                       double* dual, std::int64_t* argmin_row) {
  for (std::size_t j = 0; j < columns; ++j) {
    dual[j] = -weights[j];
    argmin_row[j] = 0;
  }
  for (std::size_t i = 1; i < rows; ++i) {
    const double* row = weights + i * columns;
    const Indices row_index = Indices{} + static_cast<std::int64_t>(i);
    std::size_t j = 0;
    for (; j + kLanes <= columns; j += kLanes) {
      const Doubles cost = Doubles{} - load<Doubles>(row + j);
      const Doubles current = load<Doubles>(dual + j);
      const auto lower = cost < current;
      store(dual + j, lower ? cost : current);
      store(argmin_row + j, lower ? row_index : load<Indices>(argmin_row + j));
    }
    for (; j < columns; ++j) {
      if (-row[j] < dual[j]) {
        dual[j] = -row[j];
        argmin_row[j] = static_cast<std::int64_t>(i);
      }
    }
  }
}

template <typename T>
void fit(std::vector<T>& buffer, std::size_t size) {
  if (buffer.size() < size) buffer.resize(size);
}

// Solves the min-cost form on a rows x columns row-major weight matrix with rows <= columns,
// matching every row. On return column_of_row and row_of_column hold the matching.
class SapRun {
 public:
  SapRun(const double* weights, std::size_t rows, std::size_t columns, SapWorkspace& workspace)
      : weights_(weights), rows_(rows), columns_(columns), ws_(workspace) {
    fit(ws_.column_dual, columns);
    fit(ws_.distance, columns);
    fit(ws_.free_penalty, columns);
    fit(ws_.predecessor, columns);
    fit(ws_.row_of_column, columns);
    fit(ws_.column_of_row, rows);
    fit(ws_.free_rows, rows);
    fit(ws_.match_count, rows);
    fit(ws_.scanned_columns, rows);
    fit(ws_.scanned_distance, rows);
    fit(ws_.scanned_dual, rows);
    dual_ = ws_.column_dual.data();
    row_of_column_ = ws_.row_of_column.data();
    column_of_row_ = ws_.column_of_row.data();
  }

  void run() {
    if (rows_ == 0) return;
    std::fill_n(row_of_column_, columns_, -1);
    std::fill_n(column_of_row_, rows_, -1);
    if (columns_ == 1) {
      row_of_column_[0] = 0;
      column_of_row_[0] = 0;
      return;
    }
    std::size_t free_count = 0;
    if (rows_ == columns_) {
      free_count = reduce_columns();
    } else {
      std::fill_n(dual_, columns_, 0.0);
      for (std::size_t i = 0; i < rows_; ++i) ws_.free_rows[free_count++] = std::int64_t(i);
    }
    free_count = augmenting_row_reduction(free_count);
    free_count = augmenting_row_reduction(free_count);
    for (std::size_t j = 0; j < columns_; ++j) {
      ws_.free_penalty[j] = row_of_column_[j] < 0 ? 0.0 : kInfinity;
    }
    for (std::size_t f = 0; f < free_count; ++f) augment(ws_.free_rows[f]);
  }

 private:
  const double* row(std::int64_t i) const { return weights_ + std::size_t(i) * columns_; }

  // Column reduction and reduction transfer (square problems); returns the free row count.
  std::size_t reduce_columns() {
    std::int64_t* argmin_row = ws_.predecessor.data();
    std::int64_t* matches = ws_.match_count.data();
    column_minima(weights_, rows_, columns_, dual_, argmin_row);
    std::fill_n(matches, rows_, 0);
    for (std::size_t jj = columns_; jj-- > 0;) {
      const std::int64_t j = std::int64_t(jj);
      const std::int64_t i = argmin_row[j];
      if (++matches[i] == 1) {
        column_of_row_[i] = j;
        row_of_column_[j] = i;
      } else if (dual_[j] < dual_[column_of_row_[i]]) {
        row_of_column_[column_of_row_[i]] = -1;
        column_of_row_[i] = j;
        row_of_column_[j] = i;
      }
    }
    std::size_t free_count = 0;
    for (std::size_t i = 0; i < rows_; ++i) {
      if (matches[i] == 0) {
        ws_.free_rows[free_count++] = std::int64_t(i);
      } else if (matches[i] == 1) {
        const std::int64_t own = column_of_row_[i];
        const TwoSmallest two = two_smallest_reduced_costs(row(std::int64_t(i)), dual_, columns_);
        const double other = two.first_column == own ? two.second : two.first;
        const double own_reduced = -row(std::int64_t(i))[own] - dual_[own];
        dual_[own] -= other - own_reduced;
      }
    }
    return free_count;
  }

  // One pass of Jonker-Volgenant augmenting row reduction over the free rows (an auction step
  // per row); returns the number of rows still free, kept at the front of free_rows.
  std::size_t augmenting_row_reduction(std::size_t free_count) {
    std::int64_t* free_rows = ws_.free_rows.data();
    std::size_t step_budget = 4 * rows_ + 16;
    std::size_t next = 0;
    std::size_t still_free = 0;
    while (next < free_count) {
      const std::int64_t i = free_rows[next++];
      const TwoSmallest two = two_smallest_reduced_costs(row(i), dual_, columns_);
      std::int64_t target = two.first_column;
      std::int64_t displaced = row_of_column_[target];
      const bool strict = two.first < two.second;
      if (strict) {
        dual_[target] -= two.second - two.first;
      } else if (displaced >= 0) {
        target = two.second_column;
        displaced = row_of_column_[target];
      }
      column_of_row_[i] = target;
      row_of_column_[target] = i;
      if (displaced >= 0) {
        column_of_row_[displaced] = -1;
        if (strict && step_budget > 0) {
          --step_budget;
          free_rows[--next] = displaced;
        } else {
          free_rows[still_free++] = displaced;
        }
      }
    }
    return still_free;
  }

  // Dijkstra from the free row `start` to the nearest unmatched column, then the dual update
  // and the augmentation along the path.
  void augment(std::int64_t start) {
    double* distance = ws_.distance.data();
    std::int64_t* predecessor = ws_.predecessor.data();
    const double* free_penalty = ws_.free_penalty.data();
    std::size_t scanned = 0;
    ScanMinimum minimum =
        scan_first_row(row(start), dual_, free_penalty, distance, predecessor, columns_, start);
    while (minimum.lowest_free > minimum.lowest) {
      const std::int64_t column = minimum.column;
      const std::int64_t next_row = row_of_column_[column];
      ws_.scanned_columns[scanned] = column;
      ws_.scanned_distance[scanned] = distance[column];
      ws_.scanned_dual[scanned] = dual_[column];
      ++scanned;
      const double offset = minimum.lowest + row(next_row)[column] + dual_[column];
      dual_[column] = -kInfinity;
      distance[column] = kInfinity;
      minimum = scan_next_row(row(next_row), dual_, free_penalty, distance, predecessor, columns_,
                              offset, next_row);
    }
    const double lowest = minimum.lowest_free;
    std::size_t sink = 0;
    while (!(free_penalty[sink] == 0.0 && distance[sink] == lowest)) ++sink;
    for (std::size_t s = 0; s < scanned; ++s) {
      dual_[ws_.scanned_columns[s]] = ws_.scanned_dual[s] + ws_.scanned_distance[s] - lowest;
    }
    ws_.free_penalty[sink] = kInfinity;
    std::int64_t column = std::int64_t(sink);
    while (true) {
      const std::int64_t i = predecessor[column];
      row_of_column_[column] = i;
      std::swap(column, column_of_row_[i]);
      if (i == start) break;
    }
  }

  const double* weights_;
  std::size_t rows_;
  std::size_t columns_;
  SapWorkspace& ws_;
  double* dual_ = nullptr;
  std::int64_t* row_of_column_ = nullptr;
  std::int64_t* column_of_row_ = nullptr;
};

void transpose(const double* source, std::size_t rows, std::size_t columns, double* target) {
  constexpr std::size_t kBlock = 32;
  for (std::size_t i0 = 0; i0 < rows; i0 += kBlock) {
    const std::size_t i1 = std::min(rows, i0 + kBlock);
    for (std::size_t j0 = 0; j0 < columns; j0 += kBlock) {
      const std::size_t j1 = std::min(columns, j0 + kBlock);
      for (std::size_t i = i0; i < i1; ++i) {
        for (std::size_t j = j0; j < j1; ++j) target[j * rows + i] = source[i * columns + j];
      }
    }
  }
}

}  // namespace

void SapSolver::solve_into(const AssignmentProblem& problem, Assignment& out) {
  out.pairs.clear();
  out.objective = 0.0;
  const std::size_t robots = problem.robots();
  const std::size_t skills = problem.skills();
  if (robots == 0 || skills == 0) return;
  const bool transposed = robots > skills;
  const double* weights = problem.weights().data();
  if (const int exponent = unit_scale_exponent(largest_weight(problem));
      std::abs(exponent) > kLargestUnscaledExponent) {
    fit(workspace_.scaled, robots * skills);
    for (std::size_t pair = 0; pair < robots * skills; ++pair) {
      workspace_.scaled[pair] = std::ldexp(weights[pair], exponent);
    }
    weights = workspace_.scaled.data();
  }
  std::size_t rows = robots;
  std::size_t columns = skills;
  if (transposed) {
    fit(workspace_.transposed, robots * skills);
    transpose(weights, robots, skills, workspace_.transposed.data());
    weights = workspace_.transposed.data();
    rows = skills;
    columns = robots;
  }
  SapRun(weights, rows, columns, workspace_).run();
  out.pairs.reserve(rows);
  if (!transposed) {
    for (std::size_t robot = 0; robot < robots; ++robot) {
      const auto skill = std::size_t(workspace_.column_of_row[robot]);
      if (problem.executable(robot, skill)) out.pairs.push_back({robot, skill});
    }
  } else {
    for (std::size_t robot = 0; robot < robots; ++robot) {
      const std::int64_t skill = workspace_.row_of_column[robot];
      if (skill >= 0 && problem.executable(robot, std::size_t(skill))) {
        out.pairs.push_back({robot, std::size_t(skill)});
      }
    }
  }
  out.objective = objective_of(problem, out.pairs);
}

Result<Assignment> SapSolver::solve(const AssignmentProblem& problem) {
  Assignment assignment;
  solve_into(problem, assignment);
  return assignment;
}

}  // namespace lipbench::allocation
