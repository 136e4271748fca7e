#pragma once
// Skill weights of LiP-LLM's task allocation (paper §III-C, equations (1) and (2)).

#include <string>
#include <vector>

#include "harness/skill.h"
#include "harness/world.h"
#include "planners/allocation/assignment.h"

namespace lipbench::lip_llm {

/// The weight matrix w_jk for `robots` (rows) and `skills` (columns) in `state`:
///  - arm j, skill k that j may execute now: w = 1 - alpha * d', equation (1), where d' is the
///    distance [m] from the arm's base to the skill's object divided by the largest such distance
///    over the arms that may execute the skill (so d' is in (0, 1] and the nearest arm weighs most);
///  - mobile robot j: w = 1 when it may execute skill k now, equation (2);
///  - 0 for every pair the robot may not execute: wrong kind, out of reach, colour constraint, or
///    any other violated precondition (harness/rules.h).
/// alpha must be in [0, 1); throws std::invalid_argument otherwise.
allocation::AssignmentProblem skill_weights(const Environment& env, const WorldState& state,
                                            const std::vector<std::string>& robots,
                                            const std::vector<Skill>& skills, double alpha);

}  // namespace lipbench::lip_llm
