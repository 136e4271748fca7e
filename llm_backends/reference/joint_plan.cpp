#include "llm_backends/reference/joint_plan.h"

#include <algorithm>
#include <set>

namespace lipbench::llm::reference {

std::map<std::string, Capability> capabilities_from(const TextWorld& world,
                                                    bool ignore_constraints) {
  std::map<std::string, Capability> result;
  for (const auto& r : world.robots) {
    Capability c{
        r.arm, r.area, ignore_constraints ? std::vector<std::string>{} : r.allowed_colours, {}, {}};
    result[r.name] = c;
  }
  return result;
}

bool can_execute(const TextWorld& world, const std::string& robot, const Capability& capability,
                 const PlanSkill& skill) {
  const TextObject* object = world.object(skill.object);
  if (!object) return false;
  // An object on a mobile robot travels with that robot: no other can transport it.
  if (skill.transport)
    return !capability.arm &&
           (object->location.kind != TextLocation::Kind::robot || object->location.name == robot);
  if (!capability.arm) return false;
  if (world.area_of(skill.object) != capability.area) return false;
  if (object->location.kind == TextLocation::Kind::robot) return false;
  if (capability.out_of_reach.count(skill.object) || capability.out_of_reach.count(skill.target) ||
      capability.refused_targets.count(skill.target))
    return false;
  if (!capability.colours.empty()) {
    const std::string colour = skill.object.substr(0, skill.object.find(' '));
    if (std::find(capability.colours.begin(), capability.colours.end(), colour) ==
        capability.colours.end()) {
      return false;
    }
  }
  return true;
}

std::pair<std::vector<std::map<std::string, PlanSkill>>, std::vector<PlanSkill>> schedule_rounds(
    const TextWorld& initial, const std::vector<PlanSkill>& skills,
    const std::vector<std::pair<std::size_t, std::size_t>>& edges,
    const std::map<std::string, Capability>& capabilities,
    const std::vector<std::string>& robot_order) {
  TextWorld world = initial;
  std::vector<std::map<std::string, PlanSkill>> rounds;
  std::set<std::size_t> done;
  std::set<std::size_t> impossible;
  while (done.size() + impossible.size() < skills.size()) {
    std::map<std::string, PlanSkill> round;
    std::vector<std::size_t> taken;
    for (std::size_t k = 0; k < skills.size(); ++k) {
      if (done.count(k) || impossible.count(k)) continue;
      bool ready = std::all_of(edges.begin(), edges.end(),
                               [&](const auto& e) { return e.second != k || done.count(e.first); });
      if (!ready) continue;
      bool anyone = false;
      for (const auto& robot : robot_order) {
        auto cap = capabilities.find(robot);
        if (cap == capabilities.end() || !can_execute(world, robot, cap->second, skills[k]))
          continue;
        anyone = true;
        if (round.count(robot)) continue;
        round[robot] = skills[k];
        taken.push_back(k);
        break;
      }
      if (!anyone) impossible.insert(k);
    }
    if (taken.empty()) break;
    for (std::size_t k : taken) {
      apply_skill(world, skills[k]);
      done.insert(k);
    }
    rounds.push_back(std::move(round));
  }
  std::vector<PlanSkill> left;
  for (std::size_t k = 0; k < skills.size(); ++k) {
    if (!done.count(k)) left.push_back(skills[k]);
  }
  return {rounds, left};
}

}  // namespace lipbench::llm::reference
