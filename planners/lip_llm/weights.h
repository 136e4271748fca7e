#pragma once
// Skill weights of LiP-LLM's task allocation (paper §III-C, equations (1) and (2)).

#include <string>
#include <string_view>
#include <vector>

#include "harness/skill.h"
#include "harness/world.h"
#include "planners/allocation/assignment.h"

namespace lipbench::lip_llm {

/// What the distance of equation (1) is divided by to make it "normalized" (docs/lip-llm.md).
enum class DistanceScale {
  /// d' = min(d / reach_j, 1): the distance over the arm's own reach radius, a fixed scale, so a
  /// far object weighs less even when only one arm may take it (the default).
  reach,
  /// d' = d / max d over the arms that may execute the skill now: the farthest (or only) capable
  /// arm always weighs exactly 1 - alpha.
  farthest,
};

/// Parses "reach" or "farthest"; throws std::invalid_argument naming `planner` otherwise.
DistanceScale parse_distance_scale(std::string_view planner, std::string_view text);

/// The weight matrix w_jk for `robots` (rows) and `skills` (columns) in `state`:
///  - arm j, skill k that j may execute now: w = 1 - alpha * d', equation (1), where d is the
///    distance [m] from the arm's base to the skill's object and d' is d normalized by `scale`
///    (d' in [0, 1], so w in [1 - alpha, 1]);
///  - mobile robot j: w = 1 when it may execute skill k now, equation (2);
///  - 0 for every pair the robot may not execute: wrong kind, out of reach, colour constraint, or
///    any other violated precondition (harness/rules.h).
/// alpha must be in [0, 1); throws std::invalid_argument otherwise.
allocation::AssignmentProblem skill_weights(const Environment& env, const WorldState& state,
                                            const std::vector<std::string>& robots,
                                            const std::vector<Skill>& skills, double alpha,
                                            DistanceScale scale = DistanceScale::reach);

}  // namespace lipbench::lip_llm
