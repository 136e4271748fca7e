#include "harness/world.h"

#include <algorithm>
#include <limits>
#include <queue>
#include <stdexcept>

namespace lipbench {

std::string to_string(Colour colour) {
  switch (colour) {
    case Colour::red:
      return "red";
    case Colour::blue:
      return "blue";
    case Colour::yellow:
      return "yellow";
    case Colour::green:
      return "green";
  }
  throw std::logic_error("unknown colour");
}

std::optional<Colour> parse_colour(const std::string& name) {
  for (Colour c : {Colour::red, Colour::blue, Colour::yellow, Colour::green}) {
    if (to_string(c) == name) return c;
  }
  return std::nullopt;
}

std::string to_string(ObjectKind kind) { return kind == ObjectKind::block ? "block" : "bowl"; }

namespace {
template <typename T>
const T* find_named(const std::vector<T>& items, const std::string& name) {
  auto it = std::find_if(items.begin(), items.end(), [&](const T& t) { return t.name == name; });
  return it == items.end() ? nullptr : &*it;
}
}  // namespace

const Area* Environment::find_area(const std::string& name) const {
  return find_named(areas, name);
}
const ArmSpec* Environment::find_arm(const std::string& name) const {
  return find_named(arms, name);
}
const MobileSpec* Environment::find_mobile(const std::string& name) const {
  return find_named(mobiles, name);
}
const ObjectSpec* Environment::find_object(const std::string& name) const {
  auto it = std::find_if(objects.begin(), objects.end(),
                         [&](const ObjectSpec& o) { return o.name() == name; });
  return it == objects.end() ? nullptr : &*it;
}

std::vector<std::string> Environment::robot_names() const {
  std::vector<std::string> names;
  for (const auto& a : arms) names.push_back(a.name);
  for (const auto& m : mobiles) names.push_back(m.name);
  return names;
}

std::optional<double> Environment::travel_distance(const std::string& from,
                                                   const std::string& to) const {
  if (from == to) return 0.0;
  // Dijkstra over the (small) area graph.
  std::map<std::string, double> best{{from, 0.0}};
  using Item = std::pair<double, std::string>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> frontier;
  frontier.push({0.0, from});
  while (!frontier.empty()) {
    auto [d, area] = frontier.top();
    frontier.pop();
    if (area == to) return d;
    if (d > best[area]) continue;
    for (const auto& link : links) {
      const std::string* next = nullptr;
      if (link.from == area) next = &link.to;
      if (link.to == area) next = &link.from;
      if (!next) continue;
      double nd = d + link.length;
      auto it = best.find(*next);
      if (it == best.end() || nd < it->second) {
        best[*next] = nd;
        frontier.push({nd, *next});
      }
    }
  }
  return std::nullopt;
}

std::vector<std::string> WorldState::objects_on(const std::string& object) const {
  std::vector<std::string> result;
  for (const auto& [name, loc] : objects) {
    if (const auto* on = std::get_if<OnObject>(&loc); on && on->support == object) {
      result.push_back(name);
    }
  }
  return result;
}

bool WorldState::is_clear(const std::string& object) const { return objects_on(object).empty(); }

std::optional<std::string> WorldState::object_at_spot(const std::string& area,
                                                      const std::string& spot) const {
  for (const auto& [name, loc] : objects) {
    if (const auto* s = std::get_if<OnSpot>(&loc); s && s->area == area && s->spot == spot) {
      return name;
    }
  }
  return std::nullopt;
}

std::optional<OnSpot> WorldState::base_spot(const std::string& object) const {
  std::string current = object;
  for (std::size_t guard = 0; guard <= objects.size(); ++guard) {
    const Location& loc = objects.at(current);
    if (const auto* s = std::get_if<OnSpot>(&loc)) return *s;
    if (std::holds_alternative<OnRobot>(loc)) return std::nullopt;
    current = std::get<OnObject>(loc).support;
  }
  throw std::logic_error("cyclic support chain at " + object);
}

std::vector<std::string> WorldState::objects_on_robot(const std::string& robot) const {
  std::vector<std::string> result;
  for (const auto& [name, loc] : objects) {
    if (const auto* r = std::get_if<OnRobot>(&loc); r && r->robot == robot) result.push_back(name);
  }
  return result;
}

std::vector<std::string> WorldState::stack_below(const std::string& object) const {
  std::vector<std::string> chain{object};
  for (std::size_t guard = 0; guard <= objects.size(); ++guard) {
    const auto* on = std::get_if<OnObject>(&objects.at(chain.back()));
    if (!on) {
      std::reverse(chain.begin(), chain.end());
      return chain;
    }
    chain.push_back(on->support);
  }
  throw std::logic_error("cyclic support chain at " + object);
}

std::string describe_location(const Environment& env, const WorldState& state,
                              const Location& location) {
  (void)state;
  if (const auto* s = std::get_if<OnSpot>(&location)) return "on " + s->area + ", " + s->spot;
  if (const auto* r = std::get_if<OnRobot>(&location)) return "on " + r->robot;
  const auto& support = std::get<OnObject>(location).support;
  const ObjectSpec* spec = env.find_object(support);
  bool bowl = spec && spec->kind == ObjectKind::bowl;
  return (bowl ? "in " : "on ") + support;
}

Eigen::Vector3d Geometry::spot_position(const std::string& area, const std::string& spot) const {
  const Area* a = env_.find_area(area);
  if (!a) throw std::out_of_range("unknown area '" + area + "'");
  for (const auto& s : a->spots) {
    if (s.name == spot) return {s.position.x(), s.position.y(), a->surface_height};
  }
  throw std::out_of_range("unknown spot '" + spot + "' on " + area);
}

double Geometry::height(const std::string& object) const {
  const ObjectSpec* spec = env_.find_object(object);
  if (!spec) throw std::out_of_range("unknown object '" + object + "'");
  return spec->kind == ObjectKind::bowl ? env_.physics.bowl_height : env_.physics.block_height;
}

std::optional<Eigen::Vector3d> Geometry::object_bottom(const WorldState& state,
                                                       const std::string& object) const {
  const Location& loc = state.objects.at(object);
  if (const auto* s = std::get_if<OnSpot>(&loc)) return spot_position(s->area, s->spot);
  if (std::holds_alternative<OnRobot>(loc)) return std::nullopt;
  const std::string& support = std::get<OnObject>(loc).support;
  const ObjectSpec* spec = env_.find_object(support);
  if (spec && spec->kind == ObjectKind::bowl) {
    auto base = object_bottom(state, support);
    if (!base) return std::nullopt;
    return *base + Eigen::Vector3d(0, 0, 0.01);
  }
  return object_top(state, support);
}

std::optional<Eigen::Vector3d> Geometry::object_top(const WorldState& state,
                                                    const std::string& object) const {
  auto bottom = object_bottom(state, object);
  if (!bottom) return std::nullopt;
  return *bottom + Eigen::Vector3d(0, 0, height(object));
}

std::optional<std::string> Geometry::object_area(const WorldState& state,
                                                 const std::string& object) const {
  if (auto spot = state.base_spot(object)) return spot->area;
  std::string current = object;
  while (const auto* on = std::get_if<OnObject>(&state.objects.at(current))) current = on->support;
  const std::string& robot = std::get<OnRobot>(state.objects.at(current)).robot;
  if (const ArmSpec* arm = env_.find_arm(robot)) return arm->area;
  auto it = state.mobile_area.find(robot);
  if (it != state.mobile_area.end()) return it->second;
  return std::nullopt;
}

bool Geometry::arm_reaches(const ArmSpec& arm, const std::string& area,
                           const Eigen::Vector3d& point) const {
  if (area != arm.area) return false;
  return (point.head<2>() - arm.base.head<2>()).norm() <= arm.reach + 1e-9;
}

}  // namespace lipbench
