#pragma once
// Small hand-built worlds for the harness tests, independent of the shipped scenario files.

#include <tuple>

#include "harness/world.h"

namespace lipbench::testing {

/// One 0.6 m table with corners, middle and a handover spot; robot1 and robot2 at its lower edge
/// (x = -0.35 and 0.35), reach 1.1 m; four blocks and a green bowl; with `with_shelf`, a shelf
/// 3 m away with two handover spots and mobile1 (capacity 2) at the table.
inline Environment two_arm_table(bool with_shelf = false) {
  Environment env;
  env.name = "test";
  Area table{"living room table", "living room", 0.0, {}};
  table.spots = {{"top left corner", {-0.3, 0.3}, false},    {"top right corner", {0.3, 0.3}, false},
                 {"bottom left corner", {-0.3, -0.3}, false}, {"bottom right corner", {0.3, -0.3}, false},
                 {"middle", {0.0, 0.0}, false},               {"far end", {0.0, 2.0}, false},
                 {"handover", {0.55, 0.0}, true}};
  env.areas.push_back(table);
  for (auto [name, x, h] : {std::tuple{"robot1", -0.35, 0.3}, std::tuple{"robot2", 0.35, 0.45}}) {
    ArmSpec arm;
    arm.name = name;
    arm.area = "living room table";
    arm.base = {x, -0.55, 0.0};
    arm.home = {x, -0.4, h};
    arm.reach = 1.1;
    arm.allowed_colours = {Colour::red, Colour::blue, Colour::yellow, Colour::green};
    env.arms.push_back(arm);
  }
  for (Colour c : {Colour::red, Colour::blue, Colour::yellow, Colour::green}) {
    env.objects.push_back({c, ObjectKind::block});
  }
  env.objects.push_back({Colour::green, ObjectKind::bowl});
  if (with_shelf) {
    Area shelf{"shelf", "living room", 0.0, {}};
    shelf.spots = {{"shelf left", {-2.4, 2.5}, true}, {"shelf right", {-1.6, 2.5}, true}};
    env.areas.push_back(shelf);
    env.links.push_back({"living room table", "shelf", 3.0});
    env.mobiles.push_back({"mobile1", "living room table", 2, 0.8, 0.5});
  }
  return env;
}

/// Blocks on the four corners (red TL, blue TR, yellow BL, green BR), the bowl in the middle is
/// left out: the green bowl sits on the far end spot (out of both arms' reach).
inline WorldState corners_state(const Environment& env) {
  WorldState s;
  const std::string t = "living room table";
  s.objects["red block"] = OnSpot{t, "top left corner"};
  s.objects["blue block"] = OnSpot{t, "top right corner"};
  s.objects["yellow block"] = OnSpot{t, "bottom left corner"};
  s.objects["green block"] = OnSpot{t, "bottom right corner"};
  s.objects["green bowl"] = OnSpot{t, "far end"};
  for (const auto& m : env.mobiles) s.mobile_area[m.name] = m.start_area;
  return s;
}

}  // namespace lipbench::testing
