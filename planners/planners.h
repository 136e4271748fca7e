#pragma once
// The built-in planners, registered explicitly into a registry.

#include "harness/planner.h"

namespace lipbench {

/// Registers every built-in planner (lip-llm, ...); throws on a duplicate name.
void register_planners(PlannerRegistry& registry);

}  // namespace lipbench
