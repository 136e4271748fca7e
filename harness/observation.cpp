#include "harness/observation.h"
#include "util/strings.h"

#include <fmt/format.h>
#include <algorithm>

namespace lipbench {

namespace {

bool may_grasp(const ArmSpec& arm, Colour colour) {
  return std::find(arm.allowed_colours.begin(), arm.allowed_colours.end(), colour) !=
         arm.allowed_colours.end();
}

}  // namespace

std::string render_observation(const Environment& env, const WorldState& state) {
  Geometry geometry(env);
  std::string out = fmt::format("Environment {}.\nAreas:\n", env.name);
  for (const auto& area : env.areas) {
    std::vector<std::string> spots;
    for (const auto& s : area.spots) spots.push_back(s.handover ? s.name + " (handover)" : s.name);
    out += fmt::format("- {} (in the {}). Spots: {}.\n", area.name, area.room, join(spots));
  }
  out += "Robots:\n";
  for (const auto& arm : env.arms) {
    std::string grasp = arm.allowed_colours.size() == 4 ? "objects of any colour" : "";
    if (grasp.empty()) {
      std::vector<std::string> colours;
      for (Colour c : arm.allowed_colours) colours.push_back(to_string(c));
      grasp = "only " + join(colours) + " objects";
    }
    out += fmt::format(
        "- {}: robot arm at the {}, base at ({:.2f}, {:.2f}) m, reach {:.2f} m. "
        "It can grasp {}.\n",
        arm.name, arm.area, arm.base.x(), arm.base.y(), arm.reach, grasp);
  }
  for (const auto& mobile : env.mobiles) {
    auto carried = state.objects_on_robot(mobile.name);
    out += fmt::format(
        "- {}: mobile robot at the {}, carries up to {} objects, carrying {}. It "
        "moves objects between areas' handover spots.\n",
        mobile.name, state.mobile_area.at(mobile.name), mobile.capacity,
        carried.empty() ? "nothing" : join(carried));
  }
  out += "Objects:\n";
  for (const auto& object : env.objects) {
    const std::string name = object.name();
    auto it = state.objects.find(name);
    if (it == state.objects.end()) continue;
    std::vector<std::string> reach, grasp;
    auto top = geometry.object_top(state, name);
    auto area = geometry.object_area(state, name);
    for (const auto& arm : env.arms) {
      if (top && area && geometry.arm_reaches(arm, *area, *top)) {
        reach.push_back(arm.name);
        if (may_grasp(arm, object.colour)) grasp.push_back(arm.name);
      }
    }
    std::string access;
    if (reach.empty()) {
      access = env.mobiles.empty() ? "No arm can reach it."
                                   : "No arm can reach it; a mobile robot must bring it.";
    } else {
      access = fmt::format("Reachable by {}; graspable by {}.", join(reach),
                           grasp.empty() ? "no robot" : join(grasp));
    }
    out += fmt::format("- {}: {}. {}\n", name, describe_location(env, state, it->second), access);
  }
  return out;
}

}  // namespace lipbench
