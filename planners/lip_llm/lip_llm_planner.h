#pragma once
// LiP-LLM (paper §III): skill list by likelihood (Algorithm 1), dependency graph by chain of
// thought with cycle detection and regeneration (Algorithm 2), and step-wise allocation of the
// graph's root nodes by the assignment problem (3) with the weights of equations (1) and (2).

#include "harness/planner.h"

namespace lipbench {

/// Registers `lip-llm` with parameters alpha (0.3), solver (sap), scoring (batched |
/// per-candidate), max_regenerations (3), max_skills (40).
void register_lip_llm_planner(PlannerRegistry& registry);

}  // namespace lipbench
