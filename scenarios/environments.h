#pragma once
// Built-in definitions of the paper's Environments A, B and C (Fig. 2), the robot constraints
// C1–C3 (Conditions 1–3 of §IV-A) and demonstration placements of the objects.

#include <string>

#include "harness/world.h"

namespace lipbench {

/// Environment "A", "B" or "C" with four blocks and four bowls; throws std::invalid_argument for
/// any other name. Arms are unconstrained (C1).
Environment builtin_environment(const std::string& name);

/// Applies constraint "C1", "C2" or "C3" to the living-room arms robot1 and robot2 (the kitchen
/// arm robot3 is never constrained); throws std::invalid_argument for any other name.
///  C1: no restriction. C2: robot1 grasps red, blue, yellow; robot2 red, green.
///  C3: robot1 grasps red, blue; robot2 yellow, green.
void apply_constraint(Environment& env, const std::string& constraint);

/// A demonstration placement of the blocks (bowls stay off the table, in storage on the first
/// area's far spots only when the environment has room). For Environment C the level "L1",
/// "L2" or "L3" chooses: blocks on the living room table; some on mobile1; all in the kitchen.
/// Throws std::invalid_argument for an unknown level.
WorldState builtin_initial_state(const Environment& env, const std::string& level = "L1");

}  // namespace lipbench
