#pragma once
// The RoCo-style dialogue planner (Zhao, Jain, Song, ICRA 2024) on lipbench's interfaces: one LLM
// agent per robot with its private view, a fixed speaking order, a shared dialogue each round
// that ends with an EXECUTE block, parsing and feasibility feedback with bounded re-plans.

#include "harness/planner.h"

namespace lipbench {

/// Registers `roco` with parameters max_calls (10 per round), max_replans (5 per round),
/// max_tokens (512 per call) and temperature (0).
void register_roco_planner(PlannerRegistry& registry);

/// The private view of one robot: the observation text with the other arms' descriptions removed
/// (mobile robots stay in view) and reachability reduced to this robot (docs/planners.md).
std::string private_view(const std::string& observation, const std::string& robot);

}  // namespace lipbench
