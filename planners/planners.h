#pragma once
// The built-in planners, registered explicitly into a registry.

#include "harness/planner.h"

namespace lipbench {

/// Registers every built-in planner (lip-llm, roco, smart-llm and the baselines oracle and
/// sequential); throws on a duplicate name.
void register_planners(PlannerRegistry& registry);

}  // namespace lipbench
