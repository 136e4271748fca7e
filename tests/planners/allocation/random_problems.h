#pragma once
// Seeded random assignment problems of the kinds the allocation tests sweep over.

#include <cstddef>
#include <random>
#include <string>
#include <vector>

#include "planners/allocation/assignment.h"

namespace lipbench::allocation::testing {

/// How the weights of a random problem are drawn.
enum class WeightKind {
  uniform,         // U[0, 1)
  small_integers,  // {0, 1, 2, 3}: many ties and zero pairs
  all_equal,       // every pair 1: every maximum assignment ties
  half_forbidden,  // U[0, 1), half the pairs forbidden
  zero_lines,      // U(0, 1], then some whole rows and columns set to 0
  binary,          // {0, 1}, like the executability weights of mobile robots
};

inline constexpr WeightKind kAllWeightKinds[] = {WeightKind::uniform,    WeightKind::small_integers,
                                                 WeightKind::all_equal,  WeightKind::half_forbidden,
                                                 WeightKind::zero_lines, WeightKind::binary};

/// A readable name of a kind, for failure messages.
inline std::string kind_name(WeightKind kind) {
  switch (kind) {
    case WeightKind::uniform:
      return "uniform";
    case WeightKind::small_integers:
      return "small_integers";
    case WeightKind::all_equal:
      return "all_equal";
    case WeightKind::half_forbidden:
      return "half_forbidden";
    case WeightKind::zero_lines:
      return "zero_lines";
    case WeightKind::binary:
      return "binary";
  }
  return "?";
}

/// A robots x skills problem of the given kind drawn from `random`.
inline AssignmentProblem random_problem(std::mt19937_64& random, std::size_t robots,
                                        std::size_t skills, WeightKind kind) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> small(0, 3);
  AssignmentProblem problem(robots, skills);
  for (std::size_t j = 0; j < robots; ++j) {
    for (std::size_t k = 0; k < skills; ++k) {
      double weight = 0.0;
      switch (kind) {
        case WeightKind::uniform:
          weight = unit(random);
          break;
        case WeightKind::small_integers:
          weight = small(random);
          break;
        case WeightKind::all_equal:
          weight = 1.0;
          break;
        case WeightKind::half_forbidden:
          weight = unit(random);
          break;
        case WeightKind::zero_lines:
          weight = 1.0 - unit(random);
          break;
        case WeightKind::binary:
          weight = unit(random) < 0.5 ? 0.0 : 1.0;
          break;
      }
      problem.set_weight(j, k, weight);
      if (kind == WeightKind::half_forbidden && unit(random) < 0.5) problem.forbid(j, k);
    }
  }
  if (kind == WeightKind::zero_lines) {
    for (std::size_t j = 0; j < robots; ++j) {
      if (unit(random) < 0.3) {
        for (std::size_t k = 0; k < skills; ++k) problem.forbid(j, k);
      }
    }
    for (std::size_t k = 0; k < skills; ++k) {
      if (unit(random) < 0.3) {
        for (std::size_t j = 0; j < robots; ++j) problem.forbid(j, k);
      }
    }
  }
  return problem;
}

/// A short description of a problem for failure messages.
inline std::string describe(const AssignmentProblem& problem) {
  std::string text = std::to_string(problem.robots());
  text.append("x").append(std::to_string(problem.skills())).append(" [");
  for (std::size_t j = 0; j < problem.robots(); ++j) {
    if (j > 0) text.append("; ");
    for (std::size_t k = 0; k < problem.skills(); ++k) {
      if (k > 0) text.append(" ");
      text.append(std::to_string(problem.weight(j, k)));
    }
  }
  text.append("]");
  return text;
}

}  // namespace lipbench::allocation::testing
