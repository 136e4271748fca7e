#pragma once
// The `sequential` baseline: LiP-LLM's skill list (Algorithm 1, the same scored prompts), then one
// skill per step executed by one robot, in list order — no dependency graph and no parallel
// allocation. Against `lip-llm` it isolates what the graph and the allocator add.

#include "harness/planner.h"

namespace lipbench {

/// Registers `sequential` with parameters alpha (0.3: how the robot of each skill is chosen, by
/// the weights of equations (1) and (2)), scoring (batched | per-candidate) and max_skills (40).
void register_sequential_planner(PlannerRegistry& registry);

}  // namespace lipbench
