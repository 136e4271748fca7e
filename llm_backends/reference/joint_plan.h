#pragma once
// The reference model's allocation of a skill list to robots, as the dialogue and single-shot
// baselines ask an LLM to do in free text: rounds of parallel skills that respect the skill
// list's dependencies and what the model believes each robot can do.

#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "llm_backends/reference/symbolic_plan.h"
#include "llm_backends/reference/world_text.h"

namespace lipbench::llm::reference {

/// What the model believes a robot can do: an arm at an area grasping some colours (empty = any),
/// or a mobile robot.
struct Capability {
  bool arm = true;
  std::string area;
  std::vector<std::string> colours;
  /// Objects and places the robot is known not to reach (environment feedback said so): it is
  /// given no pick_and_place of such an object or onto such a place.
  std::set<std::string> out_of_reach;
  /// Objects the robot is known to place nothing on (environment feedback: a block in a bowl
  /// cannot be stacked on); it may still pick them up.
  std::set<std::string> refused_targets;
};

/// Beliefs about every robot, from the world text (optionally ignoring colour constraints).
std::map<std::string, Capability> capabilities_from(const TextWorld& world,
                                                    bool ignore_constraints);

/// True when the robot is believed able to execute the skill in `world` (a transport: a mobile
/// robot, the one carrying the object when a robot carries it).
bool can_execute(const TextWorld& world, const std::string& robot, const Capability& capability,
                 const PlanSkill& skill);

/// Schedules the skill list into rounds: each round takes, in list order, the skills whose
/// dependencies were executed in earlier rounds and gives each to the first idle robot (in
/// `robot_order`) believed able to do it; skills no robot can do are left unscheduled.
/// Returns the rounds (robot -> skill) and the skills left unscheduled.
std::pair<std::vector<std::map<std::string, PlanSkill>>, std::vector<PlanSkill>> schedule_rounds(
    const TextWorld& world, const std::vector<PlanSkill>& skills,
    const std::vector<std::pair<std::size_t, std::size_t>>& edges,
    const std::map<std::string, Capability>& capabilities,
    const std::vector<std::string>& robot_order);

}  // namespace lipbench::llm::reference
