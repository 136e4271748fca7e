#include "scenarios/environments.h"

#include <stdexcept>

namespace lipbench {

namespace {

const std::vector<Colour> kAllColours{Colour::red, Colour::blue, Colour::yellow, Colour::green};

/// A square table of half-width 0.3 m centred at (cx, cy) with corners, sides, middle and a
/// handover spot beside its right edge.
Area make_table(const std::string& name, const std::string& room, double cx, double cy) {
  Area area{name, room, 0.0, {}};
  auto add = [&](const std::string& spot, double x, double y, bool handover = false) {
    area.spots.push_back({spot, Eigen::Vector2d(cx + x, cy + y), handover});
  };
  add("top left corner", -0.3, 0.3);
  add("top right corner", 0.3, 0.3);
  add("bottom left corner", -0.3, -0.3);
  add("bottom right corner", 0.3, -0.3);
  add("middle", 0.0, 0.0);
  add("top side", 0.0, 0.3);
  add("bottom side", 0.0, -0.3);
  add("left side", -0.3, 0.0);
  add("right side", 0.3, 0.0);
  add("handover", 0.55, 0.0, true);
  return area;
}

ArmSpec make_arm(const std::string& name, const std::string& area, double x, double y,
                 double home_height) {
  ArmSpec arm;
  arm.name = name;
  arm.area = area;
  arm.base = Eigen::Vector3d(x, y, 0.0);
  arm.home = Eigen::Vector3d(x, y + 0.15, home_height);
  arm.reach = 1.1;
  arm.allowed_colours = kAllColours;
  return arm;
}

std::vector<ObjectSpec> all_objects() {
  std::vector<ObjectSpec> objects;
  for (Colour c : kAllColours) objects.push_back({c, ObjectKind::block});
  for (Colour c : kAllColours) objects.push_back({c, ObjectKind::bowl});
  return objects;
}

}  // namespace

Environment builtin_environment(const std::string& name) {
  Environment env;
  env.name = name;
  env.objects = all_objects();
  const std::string table = "living room table";
  env.areas.push_back(make_table(table, "living room", 0.0, 0.0));
  env.arms.push_back(make_arm("robot1", table, -0.35, -0.55, 0.3));
  env.arms.push_back(make_arm("robot2", table, 0.35, -0.55, 0.45));
  if (name == "A") return env;
  if (name == "B") {
    Area shelf{"shelf", "living room", 0.0, {}};
    shelf.spots.push_back({"shelf left", Eigen::Vector2d(-2.4, 2.5), true});
    shelf.spots.push_back({"shelf middle", Eigen::Vector2d(-2.0, 2.5), true});
    shelf.spots.push_back({"shelf right", Eigen::Vector2d(-1.6, 2.5), true});
    shelf.spots.push_back({"shelf bottom", Eigen::Vector2d(-2.0, 2.3), true});
    env.areas.push_back(shelf);
    env.links.push_back({table, "shelf", 3.0});
    env.mobiles.push_back({"mobile1", table, 2, 0.8, 0.5});
    return env;
  }
  if (name == "C") {
    const std::string counter = "kitchen counter";
    env.areas.push_back(make_table(counter, "kitchen", 6.0, 0.0));
    env.arms.push_back(make_arm("robot3", counter, 6.0, -0.55, 0.35));
    env.links.push_back({table, counter, 6.0});
    env.mobiles.push_back({"mobile1", table, 2, 0.8, 0.5});
    env.mobiles.push_back({"mobile2", counter, 2, 0.8, 0.5});
    return env;
  }
  throw std::invalid_argument("unknown environment '" + name + "' (expected A, B or C)");
}

void apply_constraint(Environment& env, const std::string& constraint) {
  std::vector<Colour> robot1 = kAllColours, robot2 = kAllColours;
  if (constraint == "C2") {
    robot1 = {Colour::red, Colour::blue, Colour::yellow};
    robot2 = {Colour::red, Colour::green};
  } else if (constraint == "C3") {
    robot1 = {Colour::red, Colour::blue};
    robot2 = {Colour::yellow, Colour::green};
  } else if (constraint != "C1") {
    throw std::invalid_argument("unknown constraint '" + constraint + "' (expected C1, C2 or C3)");
  }
  for (auto& arm : env.arms) {
    if (arm.name == "robot1") arm.allowed_colours = robot1;
    if (arm.name == "robot2") arm.allowed_colours = robot2;
  }
}

WorldState builtin_initial_state(const Environment& env, const std::string& level) {
  if (level != "L1" && level != "L2" && level != "L3") {
    throw std::invalid_argument("unknown level '" + level + "' (expected L1, L2 or L3)");
  }
  WorldState state;
  for (const auto& mobile : env.mobiles) state.mobile_area[mobile.name] = mobile.start_area;
  const std::string table = "living room table";
  const bool in_kitchen = env.name == "C" && level == "L3";
  const std::string blocks_area = in_kitchen ? "kitchen counter" : table;
  state.objects["red block"] = OnSpot{blocks_area, "top left corner"};
  state.objects["blue block"] = OnSpot{blocks_area, "top right corner"};
  state.objects["yellow block"] = OnSpot{blocks_area, "bottom left corner"};
  state.objects["green block"] = OnSpot{blocks_area, "bottom right corner"};
  if (env.name == "B") state.objects["green block"] = OnSpot{"shelf", "shelf left"};
  if (env.name == "C" && level == "L2") state.objects["green block"] = OnRobot{"mobile1"};
  // Bowls wait at the sides of the first table; Environment B keeps them on the shelf.
  if (env.name == "B") {
    state.objects["red bowl"] = OnSpot{"shelf", "shelf middle"};
    state.objects["blue bowl"] = OnSpot{"shelf", "shelf right"};
    state.objects["yellow bowl"] = OnSpot{"shelf", "shelf bottom"};
    state.objects["green bowl"] = OnSpot{table, "left side"};
  } else {
    state.objects["red bowl"] = OnSpot{table, "left side"};
    state.objects["blue bowl"] = OnSpot{table, "right side"};
    state.objects["yellow bowl"] = OnSpot{table, "top side"};
    state.objects["green bowl"] = OnSpot{table, "bottom side"};
  }
  return state;
}

}  // namespace lipbench
