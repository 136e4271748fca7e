#include "scenarios/documents.h"
#include "util/strings.h"
#include "util/text_scanner.h"

#include <algorithm>
#include <string_view>

namespace lipbench {
namespace scenario_detail {

std::optional<ObjectSpec> parse_object_name(const std::string& name) {
  auto space = name.find(' ');
  if (space == std::string::npos) return std::nullopt;
  auto colour = parse_colour(name.substr(0, space));
  const std::string kind = name.substr(space + 1);
  if (!colour || (kind != "block" && kind != "bowl")) return std::nullopt;
  return ObjectSpec{*colour, kind == "block" ? ObjectKind::block : ObjectKind::bowl};
}

// ---------------------------------------------------------------------------------------------
// Placements.

/// Parses {"objects": {name: location}, "mobiles": {name: area}} for `env`, which must declare
/// exactly the objects to place (all of them are placed).
std::optional<WorldState> parse_placement(Reader& r, const json& j, const std::string& path,
                                          const Environment& env) {
  const std::size_t errors_before = r.error_count();
  WorldState state;
  for (const auto& mobile : env.mobiles) state.mobile_area[mobile.name] = mobile.start_area;
  const json* objects = r.object(j, path, "objects");
  if (!objects) return std::nullopt;
  const std::string opath = child_path(path, "objects");
  for (const auto& [name, where] : objects->items()) {
    const std::string p = child_path(opath, name);
    const ObjectSpec* spec = env.find_object(name);
    if (!spec) {
      r.error(p, parse_object_name(name) ? "object '" + name + "' is not present here"
                                         : "unknown object '" + name + "'");
      continue;
    }
    if (!where.is_object() || where.size() < 1) {
      r.error(p,
              "expected a location: {\"spot\"[, \"area\"]}, {\"on\": block}, {\"in\": bowl} "
              "or {\"robot\": mobile robot}");
      continue;
    }
    if (where.contains("spot")) {
      r.known_fields(where, p, {"spot", "area"});
      auto spot = r.string(where, p, "spot");
      auto area = r.string(where, p, "area", false);
      if (!spot) continue;
      std::vector<std::string> areas;
      for (const auto& a : env.areas) {
        if (area && a.name != *area) continue;
        for (const auto& s : a.spots) {
          if (s.name == *spot) areas.push_back(a.name);
        }
      }
      if (area && !env.find_area(*area)) {
        r.error(child_path(p, "area"), "unknown area '" + *area + "'");
      } else if (areas.empty()) {
        r.error(child_path(p, "spot"),
                "unknown spot '" + *spot + "'" + (area ? " on " + *area : ""));
      } else if (areas.size() > 1) {
        r.error(child_path(p, "spot"), "spot '" + *spot + "' is ambiguous: name the area");
      } else {
        state.objects[name] = OnSpot{areas.front(), *spot};
      }
    } else if (where.contains("on") || where.contains("in")) {
      const std::string key = where.contains("on") ? "on" : "in";
      r.known_fields(where, p, {key});
      auto support = r.string(where, p, key);
      if (!support) continue;
      const ObjectSpec* s = env.find_object(*support);
      if (!s) {
        r.error(child_path(p, key),
                (parse_object_name(*support) ? "object '" + *support + "' is not present here"
                                             : "unknown object '" + *support + "'"));
      } else if (*support == name) {
        r.error(child_path(p, key), "an object cannot rest on itself");
      } else if (key == "on" && s->kind != ObjectKind::block) {
        r.error(child_path(p, key), "'" + *support + "' is a bowl: use {\"in\": bowl}");
      } else if (key == "in" && s->kind != ObjectKind::bowl) {
        r.error(child_path(p, key), "'" + *support + "' is not a bowl: use {\"on\": block}");
      } else if (spec->kind == ObjectKind::bowl) {
        r.error(p, "a bowl can only stand on a spot or on a mobile robot");
      } else {
        state.objects[name] = OnObject{*support};
      }
    } else if (where.contains("robot")) {
      r.known_fields(where, p, {"robot"});
      auto robot = r.string(where, p, "robot");
      if (!robot) continue;
      if (env.find_arm(*robot)) {
        r.error(child_path(p, "robot"), "arms hold nothing at step 0: use a mobile robot");
      } else if (!env.find_mobile(*robot)) {
        r.error(child_path(p, "robot"), "unknown robot '" + *robot + "'");
      } else {
        state.objects[name] = OnRobot{*robot};
      }
    } else {
      r.error(p, "expected one of \"spot\", \"on\", \"in\", \"robot\"");
    }
  }
  if (const json* mobiles = r.object(j, path, "mobiles", false)) {
    for (const auto& [name, area] : mobiles->items()) {
      const std::string p = child_path(child_path(path, "mobiles"), name);
      if (!env.find_mobile(name)) {
        r.error(p, "unknown mobile robot '" + name + "'");
      } else if (!area.is_string() || !env.find_area(area.get<std::string>())) {
        r.error(p, "expected the name of an area");
      } else {
        state.mobile_area[name] = area.get<std::string>();
      }
    }
  }
  if (r.error_count() != errors_before) return std::nullopt;
  for (const auto& o : env.objects) {
    if (!state.objects.count(o.name())) r.error(opath, "missing placement of " + o.name());
  }
  if (r.error_count() != errors_before) return std::nullopt;
  // Physical validity: one stack per spot, one block per block, bowls within capacity, no
  // cycles, no stacks on trays, trays within capacity, nothing stacked in a bowl's block.
  std::map<std::string, std::string> spot_owner;
  std::map<std::string, int> carried;
  for (const auto& [name, where] : state.objects) {
    const std::string p = child_path(opath, name);
    if (const auto* s = std::get_if<OnSpot>(&where)) {
      auto [it, fresh] = spot_owner.insert({s->area + ", " + s->spot, name});
      if (!fresh) r.error(p, name + " and " + it->second + " both stand on " + s->spot);
    }
    if (const auto* o = std::get_if<OnObject>(&where)) {
      const ObjectSpec* support = env.find_object(o->support);
      int& count = carried[o->support];
      ++count;
      if (support->kind == ObjectKind::block && count > 1) {
        r.error(p, "two objects rest on " + o->support);
      }
      if (support->kind == ObjectKind::bowl && count > env.physics.bowl_capacity) {
        r.error(p, o->support + " holds at most " + std::to_string(env.physics.bowl_capacity) +
                       " blocks");
      }
      if (const auto* below = std::get_if<OnObject>(&state.objects.at(o->support))) {
        if (env.find_object(below->support)->kind == ObjectKind::bowl) {
          r.error(p, o->support + " is in a bowl and cannot carry " + name);
        }
      }
    }
    if (const auto* robot = std::get_if<OnRobot>(&where)) {
      const MobileSpec* mobile = env.find_mobile(robot->robot);
      if (static_cast<int>(state.objects_on_robot(robot->robot).size()) > mobile->capacity) {
        r.error(p,
                robot->robot + " carries at most " + std::to_string(mobile->capacity) + " objects");
      }
    }
  }
  if (r.error_count() != errors_before) return std::nullopt;
  for (const auto& [name, where] : state.objects) {
    if (!std::holds_alternative<OnObject>(where)) continue;
    try {
      if (!state.base_spot(name)) {
        r.error(child_path(opath, name), "stacks cannot stand on a mobile robot");
      }
    } catch (const std::logic_error&) {
      r.error(child_path(opath, name), "the objects it rests on lead back to it (a cycle)");
    }
  }
  if (r.error_count() != errors_before) return std::nullopt;
  return state;
}

// ---------------------------------------------------------------------------------------------
// Documents.

/// The "constraints" object of an environment: {name: {"description", "grasp": {arm: colours}}}.
std::map<std::string, RobotConstraint> parse_constraints(Reader& r, const json& constraints,
                                                         const Environment& env) {
  std::map<std::string, RobotConstraint> out;
  for (const auto& [name, definition] : constraints.items()) {
    const std::string p = child_path("constraints", name);
    if (name.empty() || name.find(':') != std::string::npos) {
      r.error(p,
              "a constraint name must be non-empty and must not contain ':' (it is part of "
              "trial ids)");
      continue;
    }
    if (!definition.is_object()) {
      r.error(p, std::string("expected an object, got ") + type_name(definition));
      continue;
    }
    r.known_fields(definition, p, {"description", "grasp"});
    RobotConstraint c;
    c.name = name;
    c.json = definition;
    if (auto d = r.string(definition, p, "description", false)) c.description = *d;
    const json* grasp = r.object(definition, p, "grasp");
    if (!grasp) continue;
    for (const auto& [arm, colours] : grasp->items()) {
      const std::string ap = child_path(child_path(p, "grasp"), arm);
      if (std::none_of(env.arms.begin(), env.arms.end(),
                       [&arm = arm](const ArmSpec& a) { return a.name == arm; })) {
        r.error(ap, "unknown arm '" + arm + "'");
        continue;
      }
      auto names = r.strings(*grasp, child_path(p, "grasp"), arm);
      if (!names) continue;
      std::vector<Colour>& allowed = c.grasp[arm];
      for (std::size_t i = 0; i < names->size(); ++i) {
        auto colour = parse_colour((*names)[i]);
        if (!colour) {
          r.error(index_path(ap, i),
                  "unknown colour '" + (*names)[i] + "' (expected red, blue, yellow or green)");
        } else if (std::find(allowed.begin(), allowed.end(), *colour) != allowed.end()) {
          r.error(index_path(ap, i), "'" + (*names)[i] + "' is listed twice");
        } else {
          allowed.push_back(*colour);
        }
      }
    }
    out[name] = std::move(c);
  }
  return out;
}

// Static checks that need no search: every spot that is not a handover is within reach of an
// arm of its area (otherwise nothing can ever be put there or taken from it), and when the
// environment has mobile robots every area with a handover spot is connected by links to
// every mobile's start area.
void check_reachability(const Environment& env, Reader& r) {
  const Geometry geometry(env);
  for (std::size_t a = 0; a < env.areas.size(); ++a) {
    const Area& area = env.areas[a];
    for (std::size_t i = 0; i < area.spots.size(); ++i) {
      const Spot& spot = area.spots[i];
      if (spot.handover) continue;
      const Eigen::Vector3d point(spot.position.x(), spot.position.y(), area.surface_height);
      const bool reached = std::any_of(env.arms.begin(), env.arms.end(), [&](const ArmSpec& arm) {
        return geometry.arm_reaches(arm, area.name, point);
      });
      if (!reached) {
        r.error(index_path(index_path("areas", a) + ".spots", i),
                "spot '" + spot.name + "' on " + area.name + " is out of the reach of every arm");
      }
    }
  }
  if (env.mobiles.empty()) return;
  for (const MobileSpec& mobile : env.mobiles) {
    std::set<std::string> reached = {mobile.start_area};
    for (bool grew = true; grew;) {
      grew = false;
      for (const AreaLink& link : env.links) {
        for (const auto& [from, to] :
             {std::pair(link.from, link.to), std::pair(link.to, link.from)}) {
          if (reached.count(from) && reached.insert(to).second) grew = true;
        }
      }
    }
    for (const Area& area : env.areas) {
      const bool has_handover = std::any_of(area.spots.begin(), area.spots.end(),
                                            [](const Spot& spot) { return spot.handover; });
      if (has_handover && !reached.count(area.name)) {
        r.error("links", "no route of links leads " + mobile.name + " from " + mobile.start_area +
                             " to " + area.name + " (which has a handover spot)");
      }
    }
  }
}

std::optional<EnvironmentData> parse_environment(const json& doc, const std::string& file,
                                                 std::vector<std::string>& errors) {
  Reader r(file, errors);
  const std::size_t errors_before = errors.size();
  if (!r.header(doc, "environment")) return std::nullopt;
  r.known_fields(doc, "",
                 {"kind", "format_version", "name", "description", "physics", "areas", "links",
                  "arms", "mobiles", "objects", "demo_placements", "constraints"});
  EnvironmentData data;
  data.file = file;
  data.json = doc;
  Environment& env = data.env;
  if (auto name = r.id_part(doc, "", "name")) env.name = *name;
  if (auto d = r.string(doc, "", "description", false)) data.description = *d;
  if (const json* physics = r.object(doc, "", "physics", false)) {
    PhysicalParameters& p = env.physics;
    r.known_fields(*physics, "physics",
                   {"block_height", "bowl_height", "bowl_capacity", "grasp_time", "release_time",
                    "load_time", "safety_distance"});
    auto set = [&](const char* key, double& target) {
      if (auto v = r.number(*physics, "physics", key, false)) {
        if (*v < 0) {
          r.error(child_path("physics", key), "must not be negative");
        } else {
          target = *v;
        }
      }
    };
    set("block_height", p.block_height);
    set("bowl_height", p.bowl_height);
    set("grasp_time", p.grasp_time);
    set("release_time", p.release_time);
    set("load_time", p.load_time);
    set("safety_distance", p.safety_distance);
    if (auto v = r.number(*physics, "physics", "bowl_capacity", false)) {
      if (*v < 1 || *v != static_cast<int>(*v)) {
        r.error("physics.bowl_capacity", "expected a positive whole number");
      } else {
        p.bowl_capacity = static_cast<int>(*v);
      }
    }
  }
  std::set<std::string> area_names;
  if (const json* areas = r.array(doc, "", "areas")) {
    if (areas->empty()) r.error("areas", "an environment needs at least one area");
    for (std::size_t i = 0; i < areas->size(); ++i) {
      const json& a = (*areas)[i];
      const std::string p = index_path("areas", i);
      if (!a.is_object()) {
        r.error(p, "expected an object");
        continue;
      }
      r.known_fields(a, p, {"name", "room", "surface_height", "spots", "clockwise"});
      Area area;
      auto name = r.string(a, p, "name");
      auto room = r.string(a, p, "room");
      if (!name || !room) continue;
      area.name = *name;
      area.room = *room;
      if (!area_names.insert(area.name).second) {
        r.error(child_path(p, "name"), "duplicate area '" + area.name + "'");
      }
      if (auto h = r.number(a, p, "surface_height", false)) area.surface_height = *h;
      std::set<std::string> spot_names;
      if (const json* spots = r.array(a, p, "spots")) {
        for (std::size_t k = 0; k < spots->size(); ++k) {
          const json& s = (*spots)[k];
          const std::string sp = index_path(child_path(p, "spots"), k);
          if (!s.is_object()) {
            r.error(sp, "expected an object");
            continue;
          }
          r.known_fields(s, sp, {"name", "position", "handover"});
          auto sname = r.string(s, sp, "name");
          auto pos = r.vector<2>(s, sp, "position");
          auto handover = r.boolean(s, sp, "handover");
          if (!sname || !pos) continue;
          if (!spot_names.insert(*sname).second) {
            r.error(child_path(sp, "name"), "duplicate spot '" + *sname + "' on " + area.name);
          }
          area.spots.push_back({*sname, *pos, handover.value_or(false)});
        }
      }
      if (auto ring = r.strings(a, p, "clockwise", false)) {
        for (std::size_t k = 0; k < ring->size(); ++k) {
          if (!spot_names.count((*ring)[k])) {
            r.error(index_path(child_path(p, "clockwise"), k),
                    "unknown spot '" + (*ring)[k] + "' on " + area.name);
          }
        }
        data.clockwise_rings[area.name] = *ring;
      }
      env.areas.push_back(std::move(area));
    }
  }
  std::set<std::string> robot_names;
  if (const json* arms = r.array(doc, "", "arms")) {
    for (std::size_t i = 0; i < arms->size(); ++i) {
      const json& a = (*arms)[i];
      const std::string p = index_path("arms", i);
      if (!a.is_object()) {
        r.error(p, "expected an object");
        continue;
      }
      r.known_fields(a, p,
                     {"name", "area", "base", "home", "reach", "max_speed", "max_acceleration"});
      ArmSpec arm;
      auto name = r.string(a, p, "name");
      auto area = r.string(a, p, "area");
      auto base = r.vector<3>(a, p, "base");
      auto home = r.vector<3>(a, p, "home");
      auto reach = r.number(a, p, "reach");
      if (!name || !area || !base || !home || !reach) continue;
      if (!area_names.count(*area)) r.error(child_path(p, "area"), "unknown area '" + *area + "'");
      if (!robot_names.insert(*name).second) {
        r.error(child_path(p, "name"), "duplicate robot '" + *name + "'");
      }
      arm.name = *name;
      arm.area = *area;
      arm.base = *base;
      arm.home = *home;
      arm.reach = *reach;
      if (auto v = r.number(a, p, "max_speed", false)) arm.max_speed = *v;
      if (auto v = r.number(a, p, "max_acceleration", false)) arm.max_acceleration = *v;
      if (arm.reach <= 0 || arm.max_speed <= 0 || arm.max_acceleration <= 0) {
        r.error(p, "reach, max_speed and max_acceleration must be positive");
      }
      if (!(arm.reach <= kMaxCoordinate)) {
        r.error(child_path(p, "reach"),
                "must be at most " + std::to_string(static_cast<int>(kMaxCoordinate)) + " m");
      }
      arm.allowed_colours = {Colour::red, Colour::blue, Colour::yellow, Colour::green};
      env.arms.push_back(std::move(arm));
    }
  }
  if (const json* mobiles = r.array(doc, "", "mobiles", false)) {
    for (std::size_t i = 0; i < mobiles->size(); ++i) {
      const json& m = (*mobiles)[i];
      const std::string p = index_path("mobiles", i);
      if (!m.is_object()) {
        r.error(p, "expected an object");
        continue;
      }
      r.known_fields(m, p, {"name", "start_area", "capacity", "max_speed", "max_acceleration"});
      MobileSpec mobile;
      auto name = r.string(m, p, "name");
      auto area = r.string(m, p, "start_area");
      if (!name || !area) continue;
      if (!area_names.count(*area)) {
        r.error(child_path(p, "start_area"), "unknown area '" + *area + "'");
      }
      if (!robot_names.insert(*name).second) {
        r.error(child_path(p, "name"), "duplicate robot '" + *name + "'");
      }
      mobile.name = *name;
      mobile.start_area = *area;
      if (auto v = r.number(m, p, "capacity", false)) mobile.capacity = static_cast<int>(*v);
      if (auto v = r.number(m, p, "max_speed", false)) mobile.max_speed = *v;
      if (auto v = r.number(m, p, "max_acceleration", false)) mobile.max_acceleration = *v;
      if (mobile.capacity < 1 || mobile.max_speed <= 0 || mobile.max_acceleration <= 0) {
        r.error(p, "capacity, max_speed and max_acceleration must be positive");
      }
      env.mobiles.push_back(std::move(mobile));
    }
  }
  if (const json* links = r.array(doc, "", "links", false)) {
    for (std::size_t i = 0; i < links->size(); ++i) {
      const json& l = (*links)[i];
      const std::string p = index_path("links", i);
      if (!l.is_object()) {
        r.error(p, "expected an object");
        continue;
      }
      r.known_fields(l, p, {"from", "to", "length"});
      auto from = r.string(l, p, "from");
      auto to = r.string(l, p, "to");
      auto length = r.number(l, p, "length");
      if (!from || !to || !length) continue;
      if (!area_names.count(*from)) r.error(child_path(p, "from"), "unknown area '" + *from + "'");
      if (!area_names.count(*to)) r.error(child_path(p, "to"), "unknown area '" + *to + "'");
      if (!(*length > 0 && *length <= kMaxCoordinate)) {
        r.error(child_path(p, "length"), "must be positive and at most " +
                                             std::to_string(static_cast<int>(kMaxCoordinate)) +
                                             " m");
      }
      env.links.push_back({*from, *to, *length});
    }
  }
  if (auto objects = r.strings(doc, "", "objects")) {
    std::set<std::string> seen;
    for (std::size_t i = 0; i < objects->size(); ++i) {
      const std::string& name = (*objects)[i];
      auto spec = parse_object_name(name);
      if (!spec) {
        r.error(index_path("objects", i),
                "unknown object '" + name + "' (expected '<red|blue|yellow|green> <block|bowl>')");
        continue;
      }
      if (!seen.insert(name).second) {
        r.error(index_path("objects", i), "duplicate object '" + name + "'");
        continue;
      }
      env.objects.push_back(*spec);
    }
  }
  if (errors.size() != errors_before) return std::nullopt;
  if (const json* constraints = r.object(doc, "", "constraints", false)) {
    data.constraints = parse_constraints(r, *constraints, env);
  }
  check_reachability(env, r);
  if (errors.size() != errors_before) return std::nullopt;
  if (const json* demos = r.array(doc, "", "demo_placements", false)) {
    for (std::size_t i = 0; i < demos->size(); ++i) {
      const json& d = (*demos)[i];
      const std::string p = index_path("demo_placements", i);
      r.known_fields(d, p, {"level", "objects", "mobiles"});
      std::string level;
      if (auto l = r.string(d, p, "level", false)) level = *l;
      if (data.demo_placements.count(level)) {
        r.error(p, "duplicate demo placement" + (level.empty() ? "" : " for level " + level));
        continue;
      }
      if (auto state = parse_placement(r, d, p, env)) data.demo_placements[level] = *state;
    }
  }
  if (errors.size() != errors_before) return std::nullopt;
  return data;
}

/// True when `id` is an instruction id: an upper-case letter, upper-case letters or digits, a
/// hyphen and two digits ("G3-07", "DCT-15").
bool is_instruction_id(std::string_view id) {
  TextScanner s(id);
  const auto upper_or_digit = [](unsigned char c) {
    return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
  };
  const std::string_view head = s.take_while(upper_or_digit);
  if (head.empty() || !(head[0] >= 'A' && head[0] <= 'Z') || !s.consume("-")) return false;
  return s.take_digits().size() == 2 && s.at_end();
}

std::optional<Suite> parse_suite(const json& doc, const std::string& file,
                                 std::vector<std::string>& errors) {
  Reader r(file, errors);
  const std::size_t errors_before = errors.size();
  if (!r.header(doc, "instruction_suite")) return std::nullopt;
  r.known_fields(
      doc, "",
      {"kind", "format_version", "id", "name", "experiment", "description", "instructions"});
  Suite suite;
  suite.file = file;
  if (auto v = r.id_part(doc, "", "id")) suite.id = *v;
  if (auto v = r.string(doc, "", "name")) suite.name = *v;
  if (auto v = r.string(doc, "", "experiment")) suite.experiment = *v;
  if (auto v = r.string(doc, "", "description", false)) suite.description = *v;
  std::set<std::string> ids;
  if (const json* list = r.array(doc, "", "instructions")) {
    for (std::size_t i = 0; i < list->size(); ++i) {
      const json& j = (*list)[i];
      const std::string p = index_path("instructions", i);
      if (!j.is_object()) {
        r.error(p, "expected an object");
        continue;
      }
      r.known_fields(j, p,
                     {"id", "text", "objects", "goal", "placements", "reference_plans", "comment"});
      Instruction ins;
      ins.group = suite.id;
      ins.file = file;
      ins.path = p;
      ins.json = j;
      auto id = r.id_part(j, p, "id");
      auto text = r.string(j, p, "text");
      auto objects = r.strings(j, p, "objects");
      const json* goal = r.field(j, p, "goal", true);
      const json* placements = r.array(j, p, "placements");
      if (auto c = r.field(j, p, "comment", false); c && !c->is_string()) {
        r.error(child_path(p, "comment"), "expected a string");
      }
      if (text && text->size() > kMaxInstructionCharacters) {
        r.error(child_path(p, "text"), "an instruction of " + std::to_string(text->size()) +
                                           " characters; at most " +
                                           std::to_string(kMaxInstructionCharacters) + " are read");
      }
      if (!id || !text || !objects || !goal || !placements) continue;
      if (!is_instruction_id(*id) || id->rfind(suite.id + "-", 0) != 0) {
        r.error(child_path(p, "id"),
                "instruction id '" + *id + "' must be '" + suite.id + "-NN' (two digits)");
      }
      if (!ids.insert(*id).second)
        r.error(child_path(p, "id"), "duplicate instruction id '" + *id + "'");
      std::set<std::string> seen;
      for (std::size_t k = 0; k < objects->size(); ++k) {
        const std::string& o = (*objects)[k];
        if (!parse_object_name(o)) {
          r.error(index_path(child_path(p, "objects"), k), "unknown object '" + o + "'");
        } else if (!seen.insert(o).second) {
          r.error(index_path(child_path(p, "objects"), k), "object '" + o + "' is listed twice");
        }
      }
      if (objects->empty()) r.error(child_path(p, "objects"), "an instruction needs objects");
      ins.id = *id;
      ins.text = *text;
      ins.objects = *objects;
      ins.goal = *goal;
      ins.placements = *placements;
      for (std::size_t k = 0; k < placements->size(); ++k) {
        const json& pl = (*placements)[k];
        const std::string pp = index_path(child_path(p, "placements"), k);
        if (!pl.is_object()) {
          r.error(pp, "expected an object");
          continue;
        }
        r.known_fields(pl, pp, {"env", "level", "objects", "mobiles"});
        r.string(pl, pp, "env");
        r.string(pl, pp, "level", false);
        r.object(pl, pp, "objects");
      }
      if (const json* refs = r.array(j, p, "reference_plans", false)) {
        for (std::size_t k = 0; k < refs->size(); ++k) {
          const json& ref = (*refs)[k];
          const std::string rp = index_path(child_path(p, "reference_plans"), k);
          if (!ref.is_object()) {
            r.error(rp, "expected an object");
            continue;
          }
          r.known_fields(ref, rp, {"env", "level", "constraint", "steps"});
          ReferencePlan plan;
          plan.path = rp;
          auto env = r.string(ref, rp, "env");
          auto constraint = r.string(ref, rp, "constraint");
          auto level = r.string(ref, rp, "level", false);
          const json* steps = r.array(ref, rp, "steps");
          if (!env || !constraint || !steps) continue;
          plan.env = *env;
          plan.constraint = *constraint;
          plan.level = level.value_or("");
          plan.steps = *steps;
          ins.reference_plans.push_back(std::move(plan));
        }
      }
      suite.instructions.push_back(std::move(ins));
    }
  }
  if (errors.size() != errors_before) return std::nullopt;
  return suite;
}

std::optional<Experiment> parse_experiment(const json& doc, const std::string& file,
                                           std::vector<std::string>& errors) {
  Reader r(file, errors);
  const std::size_t errors_before = errors.size();
  if (!r.header(doc, "experiment")) return std::nullopt;
  r.known_fields(doc, "",
                 {"kind", "format_version", "id", "description", "environments", "suites",
                  "constraints", "levels"});
  Experiment e;
  e.file = file;
  if (auto v = r.id_part(doc, "", "id")) e.id = *v;
  if (auto v = r.string(doc, "", "description", false)) e.description = *v;
  if (auto v = r.strings(doc, "", "environments")) e.environments = *v;
  if (auto v = r.strings(doc, "", "suites")) e.suites = *v;
  if (auto v = r.strings(doc, "", "constraints")) e.constraints = *v;
  if (auto v = r.strings(doc, "", "levels", false)) e.levels = *v;
  r.check_id_parts(e.environments, "environments");
  r.check_id_parts(e.levels, "levels");
  r.check_id_parts(e.constraints, "constraints");
  auto unique = [&](const std::vector<std::string>& items, const std::string& key) {
    std::set<std::string> seen;
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (!seen.insert(items[i]).second) {
        r.error(index_path(key, i), "'" + items[i] + "' is listed twice");
      }
    }
  };
  unique(e.environments, "environments");
  unique(e.suites, "suites");
  unique(e.constraints, "constraints");
  unique(e.levels, "levels");
  if (errors.size() != errors_before) return std::nullopt;
  return e;
}

}  // namespace scenario_detail

using namespace scenario_detail;

void apply_constraint(Environment& env, const RobotConstraint& constraint) {
  for (auto& arm : env.arms) {
    auto it = constraint.grasp.find(arm.name);
    arm.allowed_colours =
        it != constraint.grasp.end()
            ? it->second
            : std::vector<Colour>{Colour::red, Colour::blue, Colour::yellow, Colour::green};
  }
}

const RobotConstraint* EnvironmentData::constraint(const std::string& name) const {
  auto it = constraints.find(name);
  return it == constraints.end() ? nullptr : &it->second;
}

Result<EnvironmentData> load_environment_file(const std::string& path) {
  auto doc = read_json_file(path);
  if (!doc) return Unexpected<Error>{doc.error()};
  std::vector<std::string> errors;
  auto data = parse_environment(*doc, path, errors);
  if (!data) return fail(join(errors, "\n"));
  return *data;
}

Result<Suite> load_suite_file(const std::string& path) {
  auto doc = read_json_file(path);
  if (!doc) return Unexpected<Error>{doc.error()};
  std::vector<std::string> errors;
  auto suite = parse_suite(*doc, path, errors);
  if (!suite) return fail(join(errors, "\n"));
  return *suite;
}

Result<Experiment> load_experiment_file(const std::string& path) {
  auto doc = read_json_file(path);
  if (!doc) return Unexpected<Error>{doc.error()};
  std::vector<std::string> errors;
  auto e = parse_experiment(*doc, path, errors);
  if (!e) return fail(join(errors, "\n"));
  return *e;
}

}  // namespace lipbench
