#pragma once
// The RoCo-style dialogue planner (Zhao, Jain, Song, ICRA 2024) on lipbench's interfaces: one LLM
// agent per robot with its private view, a fixed speaking order, a shared dialogue each round
// that ends with an EXECUTE block, parsing and feasibility feedback with bounded re-plans, and
// the original's recovery: a round without a feasible plan moves on, a failed execution comes
// back as a failed plan in the next round's prompt (docs/roco.md).

#include "harness/planner.h"

namespace lipbench {

/// Registers `roco` with parameters max_calls (10 per dialogue), num_replans (5 dialogues per
/// round), episode_length (10 rounds), on_no_plan (move_on), history (full), max_tokens (512 per
/// call) and temperature (0); docs/roco.md describes each.
void register_roco_planner(PlannerRegistry& registry);

/// The private view of one robot, from the observation text: the robot's own line in full; the
/// other arms without their colour constraints (which they tell themselves); mobile robots in
/// full; per object what this robot can do with it: for an arm, reach and grasp; for a mobile
/// robot, whether it is on its tray or on a handover spot with nothing on it (docs/roco.md).
std::string private_view(const std::string& observation, const std::string& robot);

}  // namespace lipbench
