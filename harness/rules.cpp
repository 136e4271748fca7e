#include "harness/rules.h"

#include <algorithm>
#include <stdexcept>

namespace lipbench {

namespace {

std::string holder_reason(const Environment& env, const std::string& object, const OnRobot& on) {
  if (env.find_arm(on.robot)) return object + " is held by " + on.robot;
  return object + " is on " + on.robot;
}

/// Where the bottom of `object` would rest when placed on `target_object`.
bool area_has_handover(const Area& area) {
  return std::any_of(area.spots.begin(), area.spots.end(),
                     [](const Spot& s) { return s.handover; });
}

}  // namespace

std::optional<Eigen::Vector3d> rest_point_on(const Environment& env, const Geometry& geometry,
                                             const WorldState& state,
                                             const std::string& target_object) {
  const ObjectSpec* spec = env.find_object(target_object);
  if (spec->kind == ObjectKind::bowl) {
    auto bottom = geometry.object_bottom(state, target_object);
    if (!bottom) return std::nullopt;
    return *bottom + Eigen::Vector3d(0, 0, 0.01);
  }
  return geometry.object_top(state, target_object);
}

Status<> check_skill_preconditions(const Environment& env, const WorldState& state,
                                   const std::string& robot_name, const Skill& skill) {
  const Geometry geometry(env);
  struct {
    const ArmSpec* arm;
    const MobileSpec* mobile;
  } r{env.find_arm(robot_name), env.find_mobile(robot_name)};
  if (!r.arm && !r.mobile) throw std::logic_error("unknown robot '" + robot_name + "'");
  if (skill.is_idle()) return Ok{};
  if (auto names = check_skill_names(env, skill); !names) return names;
  const ObjectSpec& object = *env.find_object(skill.object);
  const Location& where = state.objects.at(skill.object);

  if (skill.kind == SkillKind::pick_and_place) {
    if (!r.arm) return fail(robot_name + " is a mobile robot and cannot pick_and_place");
    const ArmSpec& arm = *r.arm;
    if (const auto* on = std::get_if<OnRobot>(&where))
      return fail(holder_reason(env, skill.object, *on));
    auto top = geometry.object_top(state, skill.object);
    auto area = geometry.object_area(state, skill.object);
    if (!top || !area || !geometry.arm_reaches(arm, *area, *top)) {
      return fail(skill.object + " is not reachable by " + robot_name);
    }
    if (auto above = state.objects_on(skill.object); !above.empty()) {
      return fail(skill.object + " is not clear: " + above.front() + " is on it");
    }
    if (std::find(arm.allowed_colours.begin(), arm.allowed_colours.end(), object.colour) ==
        arm.allowed_colours.end()) {
      return fail(robot_name + " may not grasp " + to_string(object.colour) +
                  " objects (robot constraint)");
    }
    if (const ObjectSpec* target = env.find_object(skill.target)) {
      if (skill.target == skill.object) return fail("cannot place " + skill.object + " on itself");
      if (object.kind == ObjectKind::bowl) return fail("a bowl can only be placed on a spot");
      const Location& target_where = state.objects.at(skill.target);
      if (const auto* on = std::get_if<OnRobot>(&target_where)) {
        return fail("target " + holder_reason(env, skill.target, *on));
      }
      auto target_area = geometry.object_area(state, skill.target);
      auto rest = rest_point_on(env, geometry, state, skill.target);
      if (!rest || !target_area || !geometry.arm_reaches(arm, *target_area, *rest)) {
        return fail("target " + skill.target + " is not reachable by " + robot_name);
      }
      auto inside = state.objects_on(skill.target);
      if (target->kind == ObjectKind::bowl) {
        if (static_cast<int>(inside.size()) >= env.physics.bowl_capacity) {
          return fail("target " + skill.target + " is full");
        }
      } else {
        const auto* bottom = std::get_if<OnObject>(&target_where);
        const ObjectSpec* support = bottom ? env.find_object(bottom->support) : nullptr;
        if (support && support->kind == ObjectKind::bowl) {
          return fail("target " + skill.target + " is in a bowl and cannot be stacked on");
        }
        if (!inside.empty()) {
          return fail("target " + skill.target + " is not clear: " + inside.front() + " is on it");
        }
      }
      return Ok{};
    }
    const Area* area_spec = env.find_area(arm.area);
    auto spot = std::find_if(area_spec->spots.begin(), area_spec->spots.end(),
                             [&](const Spot& s) { return s.name == skill.target; });
    if (spot == area_spec->spots.end()) {
      return fail("target spot '" + skill.target + "' is not on " + robot_name + "'s area (" +
                  arm.area + ")");
    }
    if (!geometry.arm_reaches(arm, arm.area, geometry.spot_position(arm.area, spot->name))) {
      return fail("target spot '" + skill.target + "' is not reachable by " + robot_name);
    }
    if (auto occupant = state.object_at_spot(arm.area, spot->name)) {
      return fail("target spot '" + skill.target + "' is occupied by " + *occupant);
    }
    return Ok{};
  }

  // transport
  if (!r.mobile) return fail(robot_name + " is an arm and cannot transport");
  const Area* dest = env.find_area(skill.target);
  if (!area_has_handover(*dest)) return fail(skill.target + " has no handover spot");
  const std::string& here = state.mobile_area.at(robot_name);
  if (const auto* on = std::get_if<OnRobot>(&where)) {
    if (on->robot != robot_name) return fail(holder_reason(env, skill.object, *on));
    if (!env.travel_distance(here, skill.target)) {
      return fail(robot_name + " cannot drive from " + here + " to " + skill.target);
    }
    return Ok{};
  }
  const auto* spot_loc = std::get_if<OnSpot>(&where);
  const Area* source = spot_loc ? env.find_area(spot_loc->area) : nullptr;
  const Spot* spot = nullptr;
  if (source) {
    for (const auto& s : source->spots) {
      if (s.name == spot_loc->spot) spot = &s;
    }
  }
  if (!spot || !spot->handover) {
    return fail(skill.object + " is not on a handover spot or on " + robot_name + "'s tray");
  }
  if (!state.is_clear(skill.object)) {
    return fail(skill.object + " is not clear: " + state.objects_on(skill.object).front() +
                " is on it");
  }
  if (spot_loc->area == skill.target) return fail(skill.object + " is already on " + skill.target);
  if (static_cast<int>(state.objects_on_robot(robot_name).size()) >= r.mobile->capacity) {
    return fail(robot_name + "'s tray is full");
  }
  if (!env.travel_distance(here, spot_loc->area) ||
      !env.travel_distance(spot_loc->area, skill.target)) {
    return fail(robot_name + " cannot drive between " + here + ", " + spot_loc->area + " and " +
                skill.target);
  }
  return Ok{};
}

std::optional<std::string> free_handover_spot(const Environment& env, const WorldState& state,
                                              const std::string& area) {
  const Area* spec = env.find_area(area);
  if (!spec) throw std::out_of_range("unknown area '" + area + "'");
  for (const auto& spot : spec->spots) {
    if (spot.handover && !state.object_at_spot(area, spot.name)) return spot.name;
  }
  return std::nullopt;
}

Result<WorldState> apply_skill_effect(const Environment& env, const WorldState& state,
                                      const std::string& robot, const Skill& skill) {
  if (skill.is_idle()) return state;
  WorldState next = state;
  if (skill.kind == SkillKind::pick_and_place) {
    const ArmSpec* arm = env.find_arm(robot);
    if (!arm) throw std::logic_error(robot + " is not an arm");
    if (env.find_object(skill.target)) {
      next.objects[skill.object] = OnObject{skill.target};
    } else {
      next.objects[skill.object] = OnSpot{arm->area, skill.target};
    }
    return next;
  }
  if (!env.find_mobile(robot)) throw std::logic_error(robot + " is not a mobile robot");
  // The object leaves its origin (a handover spot or the tray) before the unload.
  next.objects[skill.object] = OnRobot{robot};
  auto spot = free_handover_spot(env, next, skill.target);
  if (!spot) return fail("no free handover spot on " + skill.target + " for " + skill.object);
  next.objects[skill.object] = OnSpot{skill.target, *spot};
  next.mobile_area[robot] = skill.target;
  return next;
}

ArmWaypoints arm_waypoints(const Environment& env, const WorldState& state, const ArmSpec& arm,
                           const Skill& skill) {
  const Geometry geometry(env);
  ArmWaypoints points;
  points.grasp = *geometry.object_top(state, skill.object);
  Eigen::Vector3d rest = env.find_object(skill.target)
                             ? *rest_point_on(env, geometry, state, skill.target)
                             : geometry.spot_position(arm.area, skill.target);
  points.place = rest + Eigen::Vector3d(0, 0, geometry.height(skill.object));
  return points;
}

std::vector<ArmLeg> arm_route(const Environment& env, const ArmSpec& arm, const ArmWaypoints& points) {
  constexpr double kClearance = 0.1;  // [m] above a grasp or place point when travelling
  const double travel = std::max({arm.home.z(), points.grasp.z() + kClearance, points.place.z() + kClearance});
  auto above = [&](const Eigen::Vector3d& p) { return Eigen::Vector3d(p.x(), p.y(), travel); };
  using A = ArmLeg::Action;
  return {
      {above(arm.home), 0, A::none},
      {above(points.grasp), 0, A::none},
      {points.grasp, env.physics.grasp_time, A::grasp},
      {above(points.grasp), 0, A::none},
      {above(points.place), 0, A::none},
      {points.place, env.physics.release_time, A::release},
      {above(points.place), 0, A::none},
      {arm.home, 0, A::none},
  };
}

}  // namespace lipbench
