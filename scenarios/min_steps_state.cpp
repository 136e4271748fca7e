#include "scenarios/min_steps_state.h"

#include <stdexcept>

namespace lipbench::min_steps_detail {

Model::Model(const Environment& env) : env_(env) {
  for (const auto& o : env.objects) {
    names_.push_back(o.name());
    specs_.push_back(&o);
  }
  for (std::size_t a = 0; a < env.areas.size(); ++a) {
    const Area& area = env.areas[a];
    areas_.push_back(area.name);
    area_spots_.emplace_back();
    area_handovers_.emplace_back();
    for (const auto& s : area.spots) {
      const int code = static_cast<int>(spots_.size());
      spots_.push_back({static_cast<int>(a), s.name, s.handover});
      area_spots_.back().push_back(code);
      if (s.handover) area_handovers_.back().push_back(code);
    }
  }
  for (const auto& arm : env.arms) {
    robots_.push_back(arm.name);
    robot_area_.push_back(area_index(arm.area));
  }
  for (const auto& mobile : env.mobiles) {
    robots_.push_back(mobile.name);
    robot_area_.push_back(-1);
  }
  if (static_cast<int>(spots_.size()) > kMaxSpots ||
      names_.size() + env.mobiles.size() > static_cast<std::size_t>(kSlots) ||
      robots_.size() > 64) {
    throw std::invalid_argument(
        "environment " + env.name +
        " is larger than the minimal-step search encodes (64 spots, 16 objects and mobiles)");
  }
}

const std::vector<int>& Model::area_spots(int a) const {
  return area_spots_[static_cast<std::size_t>(a)];
}

const std::vector<int>& Model::handovers(int a) const {
  return area_handovers_[static_cast<std::size_t>(a)];
}

int Model::area_index(const std::string& name) const {
  for (int a = 0; a < areas(); ++a) {
    if (areas_[static_cast<std::size_t>(a)] == name) return a;
  }
  throw std::logic_error("unknown area '" + name + "'");
}

int Model::object_index(const std::string& name) const {
  for (int i = 0; i < objects(); ++i) {
    if (names_[static_cast<std::size_t>(i)] == name) return i;
  }
  throw std::logic_error("unknown object '" + name + "'");
}

int Model::robot_index(const std::string& name) const {
  for (int r = 0; r < robot_count(); ++r) {
    if (robots_[static_cast<std::size_t>(r)] == name) return r;
  }
  throw std::logic_error("unknown robot '" + name + "'");
}

int Model::spot_code(const std::string& area, const std::string& spot) const {
  const int a = area_index(area);
  for (int code : area_spots(a)) {
    if (spots_[static_cast<std::size_t>(code)].name == spot) return code;
  }
  throw std::logic_error("unknown spot '" + spot + "' on " + area);
}

int Model::location_code(const Location& where) const {
  if (const auto* s = std::get_if<OnSpot>(&where)) return spot_code(s->area, s->spot);
  if (const auto* o = std::get_if<OnObject>(&where)) return kOnObject + object_index(o->support);
  return kOnRobot + robot_index(std::get<OnRobot>(where).robot);
}

Location Model::location(int code) const {
  if (is_spot(code)) {
    const SpotInfo& s = spot(code);
    return OnSpot{area_name(s.area), s.name};
  }
  if (is_object(code)) return OnObject{object_name(code - kOnObject)};
  return OnRobot{robot_name(code - kOnRobot)};
}

Code Model::encode(const WorldState& state) const {
  Code c{};
  for (int i = 0; i < objects(); ++i) {
    c[static_cast<std::size_t>(i)] =
        static_cast<std::uint8_t>(location_code(state.objects.at(object_name(i))));
  }
  for (int k = 0; k < mobiles(); ++k) {
    const std::string& name = env_.mobiles[static_cast<std::size_t>(k)].name;
    auto it = state.mobile_area.find(name);
    const std::string& area = it == state.mobile_area.end()
                                  ? env_.mobiles[static_cast<std::size_t>(k)].start_area
                                  : it->second;
    c[static_cast<std::size_t>(objects() + k)] = static_cast<std::uint8_t>(area_index(area));
  }
  return c;
}

WorldState Model::decode(const Code& c) const {
  WorldState state;
  for (int i = 0; i < objects(); ++i) {
    state.objects[object_name(i)] = location(c[static_cast<std::size_t>(i)]);
  }
  for (int k = 0; k < mobiles(); ++k) {
    state.mobile_area[env_.mobiles[static_cast<std::size_t>(k)].name] =
        area_name(c[static_cast<std::size_t>(objects() + k)]);
  }
  return state;
}

}  // namespace lipbench::min_steps_detail
