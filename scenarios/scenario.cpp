#include "scenarios/scenario.h"

#include "util/text_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "scenarios/environments.h"

#ifndef LIPBENCH_DEFAULT_SCENARIOS_DIR
#define LIPBENCH_DEFAULT_SCENARIOS_DIR "scenarios"
#endif

namespace lipbench {

namespace fs = std::filesystem;
using nlohmann::json;

std::string default_scenarios_dir() {
  if (const char* env = std::getenv("LIPBENCH_SCENARIOS"); env && *env) return env;
  return LIPBENCH_DEFAULT_SCENARIOS_DIR;
}

std::string make_trial_id(const TrialIdParts& p) {
  std::string id = p.experiment + ":" + p.env + ":" + p.instruction + ":";
  if (!p.level.empty()) id += p.level + ":";
  return id + p.constraint;
}

Result<TrialIdParts> parse_trial_id(const std::string& id) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    auto colon = id.find(':', start);
    parts.push_back(id.substr(start, colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  bool empty = std::any_of(parts.begin(), parts.end(), [](const auto& s) { return s.empty(); });
  if ((parts.size() != 4 && parts.size() != 5) || empty) {
    return fail("malformed trial id '" + id +
                "' (expected experiment:env:instruction:constraint, e.g. exp1:A:G2-07:C3, or "
                "experiment:env:instruction:level:constraint, e.g. exp2:C:E2-07:L3:C1)");
  }
  TrialIdParts p{parts[0], parts[1], parts[2], "", parts.back()};
  if (parts.size() == 5) p.level = parts[3];
  return p;
}

namespace {

// The largest coordinate, reach or link length an environment may give [m]: a room-sized
// scene is a few metres, and values beyond this are typing errors (1e300) that would only make
// the minimal-step search run for a long time.
constexpr double kMaxCoordinate = 1000.0;

// ---------------------------------------------------------------------------------------------
// Reading JSON with paths and collected errors.

std::string child_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string index_path(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

const char* type_name(const json& j) {
  if (j.is_null()) return "null";
  if (j.is_boolean()) return "a boolean";
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_array()) return "an array";
  return "an object";
}

/// Reads fields of one file, collecting "file: path: message" errors.
class Reader {
 public:
  Reader(std::string file, std::vector<std::string>& errors)
      : file_(std::move(file)), errors_(errors) {}

  const std::string& file() const { return file_; }
  void error(const std::string& path, const std::string& message) {
    errors_.push_back(file_ + ": " + (path.empty() ? "" : path + ": ") + message);
  }
  std::size_t error_count() const { return errors_.size(); }

  /// Errors for keys of `j` that are not in `allowed`.
  void known_fields(const json& j, const std::string& path, const std::set<std::string>& allowed) {
    if (!j.is_object()) return;
    for (const auto& [key, value] : j.items()) {
      (void)value;
      if (!allowed.count(key)) error(child_path(path, key), "unknown field '" + key + "'");
    }
  }
  const json* field(const json& j, const std::string& path, const std::string& key, bool required) {
    if (!j.is_object()) return nullptr;
    auto it = j.find(key);
    if (it == j.end()) {
      if (required) error(path, "missing field \"" + key + "\"");
      return nullptr;
    }
    return &*it;
  }
  std::optional<std::string> string(const json& j, const std::string& path, const std::string& key,
                                    bool required = true) {
    const json* f = field(j, path, key, required);
    if (!f) return std::nullopt;
    if (!f->is_string()) {
      error(child_path(path, key), std::string("expected a string, got ") + type_name(*f));
      return std::nullopt;
    }
    if (f->get<std::string>().empty()) {
      error(child_path(path, key), "must not be empty");
      return std::nullopt;
    }
    return f->get<std::string>();
  }
  /// A string that becomes part of a trial id ("exp1:A:G2-07:C3"): non-empty and without the
  /// ':' that separates the parts.
  std::optional<std::string> id_part(const json& j, const std::string& path,
                                     const std::string& key) {
    auto value = string(j, path, key);
    if (value && value->find(':') != std::string::npos) {
      error(child_path(path, key), "'" + *value +
                                       "' must not contain ':' (it separates the parts of a "
                                       "trial id)");
      return std::nullopt;
    }
    return value;
  }
  /// id_part() for every string of an array.
  void check_id_parts(const std::vector<std::string>& items, const std::string& key) {
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (items[i].find(':') != std::string::npos) {
        error(index_path(key, i), "'" + items[i] +
                                      "' must not contain ':' (it separates the parts of a "
                                      "trial id)");
      }
    }
  }
  std::optional<double> number(const json& j, const std::string& path, const std::string& key,
                               bool required = true) {
    const json* f = field(j, path, key, required);
    if (!f) return std::nullopt;
    if (!f->is_number()) {
      error(child_path(path, key), std::string("expected a number, got ") + type_name(*f));
      return std::nullopt;
    }
    return f->get<double>();
  }
  std::optional<bool> boolean(const json& j, const std::string& path, const std::string& key) {
    const json* f = field(j, path, key, false);
    if (!f) return std::nullopt;
    if (!f->is_boolean()) {
      error(child_path(path, key), std::string("expected true or false, got ") + type_name(*f));
      return std::nullopt;
    }
    return f->get<bool>();
  }
  const json* array(const json& j, const std::string& path, const std::string& key,
                    bool required = true) {
    const json* f = field(j, path, key, required);
    if (!f) return nullptr;
    if (!f->is_array()) {
      error(child_path(path, key), std::string("expected an array, got ") + type_name(*f));
      return nullptr;
    }
    return f;
  }
  const json* object(const json& j, const std::string& path, const std::string& key,
                     bool required = true) {
    const json* f = field(j, path, key, required);
    if (!f) return nullptr;
    if (!f->is_object()) {
      error(child_path(path, key), std::string("expected an object, got ") + type_name(*f));
      return nullptr;
    }
    return f;
  }
  std::optional<std::vector<std::string>> strings(const json& j, const std::string& path,
                                                  const std::string& key, bool required = true) {
    const json* a = array(j, path, key, required);
    if (!a) return std::nullopt;
    std::vector<std::string> out;
    bool ok = true;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const json& item = (*a)[i];
      if (!item.is_string() || item.get<std::string>().empty()) {
        error(index_path(child_path(path, key), i), "expected a non-empty string");
        ok = false;
        continue;
      }
      out.push_back(item.get<std::string>());
    }
    if (!ok) return std::nullopt;
    return out;
  }
  template <int N>
  std::optional<Eigen::Matrix<double, N, 1>> vector(const json& j, const std::string& path,
                                                    const std::string& key) {
    const json* a = array(j, path, key, true);
    if (!a) return std::nullopt;
    if (a->size() != N ||
        !std::all_of(a->begin(), a->end(), [](const json& x) { return x.is_number(); })) {
      error(child_path(path, key), "expected an array of " + std::to_string(N) + " numbers [m]");
      return std::nullopt;
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = (*a)[static_cast<std::size_t>(i)].get<double>();
    if (!(v.cwiseAbs().maxCoeff() <= kMaxCoordinate)) {
      error(child_path(path, key), "coordinates must lie within " +
                                       std::to_string(static_cast<int>(kMaxCoordinate)) +
                                       " m of the origin");
      return std::nullopt;
    }
    return v;
  }
  /// Checks "kind" and "format_version" of a document.
  bool header(const json& doc, const std::string& kind) {
    if (!doc.is_object()) {
      error("", "expected a JSON object");
      return false;
    }
    auto k = string(doc, "", "kind");
    if (k && *k != kind) {
      error("kind", "expected \"" + kind + "\", got \"" + *k + "\"");
      return false;
    }
    auto v = number(doc, "", "format_version");
    if (v && *v != 1) error("format_version", "unsupported format version (expected 1)");
    return k.has_value();
  }

 private:
  std::string file_;
  std::vector<std::string>& errors_;
};

Result<json> read_json_file(const std::string& path) {
  Result<std::string> text = read_text_file(path);
  if (!text) return fail(text.error().message);
  try {
    return json::parse(*text);
  } catch (const json::exception& e) {
    // parse_error for bad syntax, out_of_range for a number such as 1e999.
    return fail(path + ": not valid JSON: " + e.what());
  }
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

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (std::size_t i = 0; i < lines.size(); ++i) out += (i ? "\n" : "") + lines[i];
  return out;
}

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

std::optional<EnvironmentData> parse_environment(const json& doc, const std::string& file,
                                                 std::vector<std::string>& errors) {
  Reader r(file, errors);
  const std::size_t errors_before = errors.size();
  if (!r.header(doc, "environment")) return std::nullopt;
  r.known_fields(doc, "",
                 {"kind", "format_version", "name", "description", "physics", "areas", "links",
                  "arms", "mobiles", "objects", "demo_placements"});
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

const std::regex kInstructionId("[A-Z][A-Z0-9]*-[0-9]{2}");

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
      if (!id || !text || !objects || !goal || !placements) continue;
      if (!std::regex_match(*id, kInstructionId) || id->rfind(suite.id + "-", 0) != 0) {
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

const std::set<std::string> kConstraints{"C1", "C2", "C3"};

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
  for (std::size_t i = 0; i < e.constraints.size(); ++i) {
    if (!kConstraints.count(e.constraints[i])) {
      r.error(index_path("constraints", i),
              "unknown constraint '" + e.constraints[i] + "' (expected C1, C2 or C3)");
    }
  }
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

/// "kind" of a document, or "".
std::string document_kind(const json& doc) {
  if (doc.is_object() && doc.contains("kind") && doc["kind"].is_string()) {
    return doc["kind"].get<std::string>();
  }
  return "";
}

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

/// Bumped whenever the search's model or the simulator's rules change what l_i is.
constexpr const char* kMinStepsModel = "min-steps model 2 (arm routes at travel heights)";

std::string relative_to(const std::string& dir, const std::string& path) {
  std::error_code ec;
  auto rel = fs::relative(path, dir, ec);
  if (ec || rel.empty() || rel.native().rfind("..", 0) == 0) return path;
  return rel.generic_string();
}

}  // namespace

Result<EnvironmentData> load_environment_file(const std::string& path) {
  auto doc = read_json_file(path);
  if (!doc) return Unexpected<Error>{doc.error()};
  std::vector<std::string> errors;
  auto data = parse_environment(*doc, path, errors);
  if (!data) return fail(join_lines(errors));
  return *data;
}

Result<Suite> load_suite_file(const std::string& path) {
  auto doc = read_json_file(path);
  if (!doc) return Unexpected<Error>{doc.error()};
  std::vector<std::string> errors;
  auto suite = parse_suite(*doc, path, errors);
  if (!suite) return fail(join_lines(errors));
  return *suite;
}

Result<Experiment> load_experiment_file(const std::string& path) {
  auto doc = read_json_file(path);
  if (!doc) return Unexpected<Error>{doc.error()};
  std::vector<std::string> errors;
  auto e = parse_experiment(*doc, path, errors);
  if (!e) return fail(join_lines(errors));
  return *e;
}

Result<ScenarioCatalog> ScenarioCatalog::load(const std::string& dir,
                                              const std::vector<std::string>& overrides) {
  ScenarioCatalog cat;
  cat.dir_ = dir;
  std::vector<std::string> errors;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return fail(dir + ": not a scenarios directory");

  auto json_files = [&](const std::string& sub) {
    std::vector<std::string> files;
    const fs::path folder = fs::path(dir) / sub;
    if (!fs::is_directory(folder, ec)) return files;
    for (const auto& entry : fs::directory_iterator(folder, ec)) {
      // Anything named *.json is read, so that a directory or a special file of that name
      // is an error naming it rather than skipped.
      if (entry.path().extension() == ".json") files.push_back(entry.path().generic_string());
    }
    std::sort(files.begin(), files.end());
    return files;
  };

  // Overrides by kind.
  std::map<std::string, json> override_docs;  // path -> document
  for (const auto& file : overrides) {
    auto doc = read_json_file(file);
    if (!doc) {
      errors.push_back(doc.error().message);
      continue;
    }
    const std::string kind = document_kind(*doc);
    if (kind != "environment" && kind != "instruction_suite" && kind != "experiment") {
      errors.push_back(file +
                       ": kind: expected \"environment\", \"instruction_suite\" or "
                       "\"experiment\"");
      continue;
    }
    override_docs[file] = *doc;
  }

  // Environments.
  std::map<std::string, std::string> env_override_by_name;
  for (const auto& [file, doc] : override_docs) {
    if (document_kind(doc) != "environment") continue;
    if (auto data = parse_environment(doc, file, errors)) {
      env_override_by_name[data->env.name] = file;
      cat.environments_[data->env.name] = std::move(*data);
    }
  }
  for (const auto& file : json_files("environments")) {
    auto doc = read_json_file(file);
    if (!doc) {
      errors.push_back(doc.error().message);
      continue;
    }
    auto data = parse_environment(*doc, file, errors);
    if (!data) continue;
    const std::string stem = fs::path(file).stem().string();
    if (data->env.name != stem) {
      errors.push_back(file + ": name: environment '" + data->env.name +
                       "' must be in a file named " + data->env.name + ".json");
    }
    if (env_override_by_name.count(data->env.name)) continue;
    if (cat.environments_.count(data->env.name)) {
      errors.push_back(file + ": name: duplicate environment '" + data->env.name + "'");
      continue;
    }
    cat.environments_[data->env.name] = std::move(*data);
  }

  // Experiments.
  std::set<std::string> experiment_override_ids;
  std::vector<Experiment> experiments;
  for (const auto& [file, doc] : override_docs) {
    if (document_kind(doc) != "experiment") continue;
    if (auto e = parse_experiment(doc, file, errors)) {
      experiment_override_ids.insert(e->id);
      experiments.push_back(std::move(*e));
    }
  }
  for (const auto& file : json_files("experiments")) {
    auto doc = read_json_file(file);
    if (!doc) {
      errors.push_back(doc.error().message);
      continue;
    }
    auto e = parse_experiment(*doc, file, errors);
    if (!e || experiment_override_ids.count(e->id)) continue;
    experiments.push_back(std::move(*e));
  }
  std::sort(experiments.begin(), experiments.end(),
            [](const Experiment& a, const Experiment& b) { return a.id < b.id; });
  for (std::size_t i = 1; i < experiments.size(); ++i) {
    if (experiments[i].id == experiments[i - 1].id) {
      errors.push_back(experiments[i].file + ": id: duplicate experiment '" + experiments[i].id +
                       "' (also " + experiments[i - 1].file + ")");
    }
  }
  if (experiments.empty() && errors.empty()) {
    errors.push_back(dir + ": no experiment files in " + dir + "/experiments");
  }

  // Suites: those the experiments list, replaced by overrides of the same id, plus new ones.
  std::map<std::string, Suite> suite_overrides;  // by id
  for (const auto& [file, doc] : override_docs) {
    if (document_kind(doc) != "instruction_suite") continue;
    if (auto s = parse_suite(doc, file, errors)) suite_overrides[s->id] = std::move(*s);
  }
  std::map<std::string, std::vector<std::string>> experiment_suites;  // experiment -> suite ids
  std::set<std::string> suite_ids;
  std::set<std::string> used_overrides;
  for (auto& e : experiments) {
    for (std::size_t i = 0; i < e.environments.size(); ++i) {
      if (!cat.environments_.count(e.environments[i])) {
        errors.push_back(e.file + ": " + index_path("environments", i) + ": unknown environment '" +
                         e.environments[i] + "'");
      }
    }
    for (std::size_t i = 0; i < e.suites.size(); ++i) {
      const std::string file = (fs::path(dir) / e.suites[i]).generic_string();
      auto doc = read_json_file(file);
      if (!doc) {
        errors.push_back(e.file + ": " + index_path("suites", i) + ": " + doc.error().message);
        continue;
      }
      auto suite = parse_suite(*doc, file, errors);
      if (!suite) continue;
      if (auto it = suite_overrides.find(suite->id); it != suite_overrides.end()) {
        suite = it->second;
        used_overrides.insert(suite->id);
      }
      if (suite->experiment != e.id) {
        errors.push_back(suite->file + ": experiment: the suite names experiment '" +
                         suite->experiment + "' but " + e.file + " lists it");
      }
      if (!suite_ids.insert(suite->id).second) {
        errors.push_back(suite->file + ": id: duplicate suite id '" + suite->id + "'");
        continue;
      }
      experiment_suites[e.id].push_back(suite->id);
      cat.suites_.push_back(std::move(*suite));
    }
  }
  for (auto& [id, suite] : suite_overrides) {
    if (used_overrides.count(id)) continue;
    auto e = std::find_if(experiments.begin(), experiments.end(),
                          [&](const Experiment& x) { return x.id == suite.experiment; });
    if (e == experiments.end()) {
      errors.push_back(suite.file + ": experiment: unknown experiment '" + suite.experiment + "'");
      continue;
    }
    if (!suite_ids.insert(id).second) {
      errors.push_back(suite.file + ": id: duplicate suite id '" + id + "'");
      continue;
    }
    e->suites.push_back(relative_to(dir, suite.file));
    experiment_suites[e->id].push_back(id);
    cat.suites_.push_back(suite);
  }
  cat.experiments_ = experiments;

  // Instruction ids are unique over the catalog.
  std::map<std::string, std::string> instruction_owner;
  for (const auto& s : cat.suites_) {
    for (const auto& ins : s.instructions) {
      auto [it, fresh] = instruction_owner.insert({ins.id, s.file});
      if (!fresh) {
        errors.push_back(ins.file + ": " + ins.path + ".id: duplicate instruction id '" + ins.id +
                         "' (also in " + it->second + ")");
      }
    }
  }
  if (!errors.empty()) return fail(join_lines(errors));

  // Min-steps cache.
  std::map<std::string, MinStepsRecord> cache;
  const std::string cache_file = cat.min_steps_file();
  if (fs::exists(cache_file, ec)) {
    auto doc = read_json_file(cache_file);
    Reader r(cache_file, errors);
    if (!doc) {
      errors.push_back(doc.error().message);
    } else if (r.header(*doc, "min_steps")) {
      if (const json* list = r.array(*doc, "", "trials")) {
        for (std::size_t i = 0; i < list->size(); ++i) {
          const json& t = (*list)[i];
          const std::string p = index_path("trials", i);
          auto id = r.string(t, p, "id");
          auto steps = r.number(t, p, "min_steps");
          auto method = r.string(t, p, "method");
          auto fingerprint = r.string(t, p, "fingerprint");
          const json* plan = r.array(t, p, "plan");
          if (!id || !steps || !method || !fingerprint || !plan) continue;
          MinStepsRecord rec;
          rec.min_steps = static_cast<int>(*steps);
          rec.method = *method;
          rec.fingerprint = *fingerprint;
          rec.plan_json = *plan;
          cache[*id] = rec;
        }
      }
    }
  }

  // Trials.
  for (const auto& e : cat.experiments_) {
    for (const auto& env_name : e.environments) {
      const EnvironmentData& data = cat.environments_.at(env_name);
      for (const auto& suite_id : experiment_suites[e.id]) {
        const Suite& suite = *std::find_if(cat.suites_.begin(), cat.suites_.end(),
                                           [&](const Suite& s) { return s.id == suite_id; });
        for (const auto& ins : suite.instructions) {
          Reader r(ins.file, errors);
          // The environment restricted to the instruction's objects.
          Environment base = data.env;
          base.objects.clear();
          bool objects_ok = true;
          for (std::size_t k = 0; k < ins.objects.size(); ++k) {
            const ObjectSpec* spec = data.env.find_object(ins.objects[k]);
            if (!spec) {
              r.error(index_path(child_path(ins.path, "objects"), k),
                      "object '" + ins.objects[k] + "' is not declared in environment " + env_name +
                          " (" + data.file + ")");
              objects_ok = false;
            }
          }
          if (!objects_ok) continue;
          for (const auto& o : data.env.objects) {
            if (std::find(ins.objects.begin(), ins.objects.end(), o.name()) != ins.objects.end()) {
              base.objects.push_back(o);
            }
          }
          std::vector<std::string> levels =
              e.levels.empty() ? std::vector<std::string>{""} : e.levels;
          // Goal binding and consistency once per environment.
          const std::size_t before_goal = errors.size();
          auto goal = parse_goal(
              ins.goal, {base, data.clockwise_rings, ins.file, child_path(ins.path, "goal")});
          if (!goal) {
            errors.push_back(goal.error().message + " (environment " + env_name + ")");
            continue;
          }
          if (auto ok = check_goal_consistency(*goal, base, ins.file); !ok) {
            errors.push_back(ok.error().message);
            continue;
          }
          if (errors.size() != before_goal) continue;
          for (const auto& level : levels) {
            // The placement for this environment and level.
            const json* placement = nullptr;
            std::string placement_path;
            for (std::size_t k = 0; k < ins.placements.size(); ++k) {
              const json& pl = ins.placements[k];
              if (!pl.is_object() || pl.value("env", "") != env_name) continue;
              const std::string pl_level = pl.value("level", "");
              if (pl_level != level) continue;
              if (placement) {
                r.error(index_path(child_path(ins.path, "placements"), k),
                        "second placement for environment " + env_name +
                            (level.empty() ? "" : " level " + level));
              }
              placement = &pl;
              placement_path = index_path(child_path(ins.path, "placements"), k);
            }
            if (!placement) {
              r.error(child_path(ins.path, "placements"),
                      "no placement for environment " + env_name +
                          (level.empty() ? "" : " level " + level) + " (experiment " + e.id + ")");
              continue;
            }
            auto initial = parse_placement(r, *placement, placement_path, base);
            if (!initial) continue;
            if (evaluate(*goal, base, *initial).satisfied) {
              r.error(child_path(ins.path, "goal"),
                      "the goal already holds at step 0 in environment " + env_name +
                          (level.empty() ? "" : " level " + level));
              continue;
            }
            for (const auto& constraint : e.constraints) {
              Trial t;
              t.experiment = e.id;
              t.env_name = env_name;
              t.instruction_id = ins.id;
              t.group = suite.id;
              t.level = level;
              t.constraint = constraint;
              t.id = make_trial_id({e.id, env_name, ins.id, level, constraint});
              t.text = ins.text;
              t.env = base;
              apply_constraint(t.env, constraint);
              t.initial = *initial;
              t.goal = *goal;
              t.file = ins.file;
              t.path = ins.path;
              for (const auto& ref : ins.reference_plans) {
                if (ref.env == env_name && ref.level == level && ref.constraint == constraint) {
                  t.reference_plans.push_back(ref);
                }
              }
              t.fingerprint = fnv1a_hex(std::string(kMinStepsModel) + "\n" + data.json.dump() +
                                        "\n" + ins.json.dump() + "\n" + level + "\n" + constraint);
              if (auto it = cache.find(t.id);
                  it != cache.end() && it->second.fingerprint == t.fingerprint) {
                auto plan = parse_plan(json{{"steps", it->second.plan_json}}.dump(),
                                       cache_file + ": " + t.id, t.env);
                if (plan) {
                  it->second.plan = *plan;
                  t.min_steps = it->second;
                } else {
                  errors.push_back(plan.error().message);
                }
              }
              cat.by_id_[t.id] = cat.trials_.size();
              cat.trial_experiment_file_[t.id] = e.file;
              cat.trials_.push_back(std::move(t));
            }
          }
          // Reference plans must name a trial of this instruction.
          for (const auto& ref : ins.reference_plans) {
            if (ref.env != env_name) continue;
            const std::string id =
                make_trial_id({e.id, ref.env, ins.id, ref.level, ref.constraint});
            if (!cat.by_id_.count(id)) {
              r.error(ref.path, "names no trial of this instruction (" + id + ")");
            }
          }
        }
      }
    }
  }
  // Reference plans for environments the experiment does not use.
  for (const auto& suite : cat.suites_) {
    auto e = std::find_if(cat.experiments_.begin(), cat.experiments_.end(),
                          [&](const Experiment& x) { return x.id == suite.experiment; });
    if (e == cat.experiments_.end()) continue;
    for (const auto& ins : suite.instructions) {
      for (const auto& ref : ins.reference_plans) {
        if (std::find(e->environments.begin(), e->environments.end(), ref.env) ==
            e->environments.end()) {
          errors.push_back(ins.file + ": " + ref.path + ".env: environment '" + ref.env +
                           "' is not in experiment " + e->id);
        }
      }
    }
  }
  if (!errors.empty()) return fail(join_lines(errors));
  return cat;
}

std::vector<const Trial*> ScenarioCatalog::trials_of(const std::string& experiment) const {
  std::vector<const Trial*> out;
  for (const auto& t : trials_) {
    if (experiment.empty() || t.experiment == experiment) out.push_back(&t);
  }
  return out;
}

const Trial* ScenarioCatalog::find(const std::string& id) const {
  auto it = by_id_.find(id);
  return it == by_id_.end() ? nullptr : &trials_[it->second];
}

const EnvironmentData* ScenarioCatalog::environment(const std::string& name) const {
  auto it = environments_.find(name);
  return it == environments_.end() ? nullptr : &it->second;
}

std::vector<std::string> ScenarioCatalog::files_of(const Trial& trial) const {
  std::vector<std::string> files;
  if (const EnvironmentData* env = environment(trial.env_name)) files.push_back(env->file);
  files.push_back(trial.file);
  if (auto it = trial_experiment_file_.find(trial.id); it != trial_experiment_file_.end()) {
    files.push_back(it->second);
  }
  return files;
}

Result<std::pair<Environment, WorldState>> ScenarioCatalog::demo(const std::string& env_name,
                                                                 const std::string& constraint,
                                                                 const std::string& level) const {
  const EnvironmentData* data = environment(env_name);
  if (!data) return fail("unknown environment '" + env_name + "' in " + dir_);
  if (!kConstraints.count(constraint)) {
    return fail("unknown constraint '" + constraint + "' (expected C1, C2 or C3)");
  }
  if (data->demo_placements.empty()) return fail(data->file + ": no demo_placements");
  auto it = data->demo_placements.find(level);
  if (it == data->demo_placements.end()) it = data->demo_placements.find("");
  if (it == data->demo_placements.end()) {
    if (data->demo_placements.size() == 1) {
      it = data->demo_placements.begin();
    } else {
      return fail(data->file + ": no demo placement for level '" + level + "'");
    }
  }
  Environment env = data->env;
  apply_constraint(env, constraint);
  return std::make_pair(env, it->second);
}

std::vector<std::string> check_cached_min_steps(const Trial& trial) {
  std::vector<std::string> errors;
  if (!trial.min_steps) return errors;
  const MinStepsRecord& rec = *trial.min_steps;
  ExecutionResult run = execute_plan(trial.env, trial.initial, rec.plan, ExecutionMode::sync);
  const GoalCheck goal = evaluate(trial.goal, trial.env, run.final_state);
  if (!run.success) {
    errors.push_back("min_steps.json: " + trial.id + ": cached plan fails in the simulator: " +
                     run.failure->robot + " " + run.failure->skill + ": " + run.failure->reason);
  } else if (!goal.satisfied) {
    errors.push_back("min_steps.json: " + trial.id +
                     ": cached plan does not reach the goal: " + goal.unsatisfied.front());
  } else if (run.steps != rec.min_steps) {
    errors.push_back("min_steps.json: " + trial.id + ": cached plan has " +
                     std::to_string(run.steps) + " steps, min_steps says " +
                     std::to_string(rec.min_steps));
  }
  return errors;
}

std::vector<TrialValidation> validate_trials(const ScenarioCatalog& catalog,
                                             const std::vector<const Trial*>& trials,
                                             const ValidationOptions& options) {
  (void)catalog;
  std::vector<TrialValidation> out;
  for (const Trial* t : trials) {
    TrialValidation v;
    v.id = t->id;
    const std::string where = t->file + ": " + t->path + ": " + t->id + ": ";
    auto result = compute_min_steps(t->env, t->initial, t->goal, options.search);
    if (!result) {
      v.errors.push_back(where + result.error().message);
    } else {
      v.computed = *result;
      if (options.check_cache) {
        if (!t->min_steps) {
          v.errors.push_back("min_steps.json: " + t->id +
                             ": missing or stale (run `lipbench scenarios validate "
                             "--update-min-steps`)");
        } else if (t->min_steps->min_steps != result->steps) {
          v.errors.push_back("min_steps.json: " + t->id + ": min_steps is " +
                             std::to_string(t->min_steps->min_steps) + " but the search gives " +
                             std::to_string(result->steps));
        } else {
          for (auto& e : check_cached_min_steps(*t)) v.errors.push_back(e);
        }
      }
      for (const auto& ref : t->reference_plans) {
        auto plan =
            parse_plan(json{{"steps", ref.steps}}.dump(), t->file + ": " + ref.path, t->env);
        if (!plan) {
          v.errors.push_back(plan.error().message);
          continue;
        }
        ExecutionResult run = execute_plan(t->env, t->initial, *plan, ExecutionMode::sync);
        const GoalCheck goal = evaluate(t->goal, t->env, run.final_state);
        const std::string rp = t->file + ": " + ref.path + ": ";
        if (!run.success) {
          v.errors.push_back(rp + "reference plan fails at step " + std::to_string(run.steps) +
                             ": " + run.failure->robot + " " + run.failure->skill + ": " +
                             run.failure->reason);
        } else if (!goal.satisfied) {
          v.errors.push_back(rp +
                             "reference plan does not reach the goal: " + goal.unsatisfied.front());
        } else if (run.steps < result->steps) {
          v.errors.push_back(rp + "reference plan has " + std::to_string(run.steps) +
                             " steps, fewer than the search's minimum " +
                             std::to_string(result->steps) + " (the search model is wrong)");
        }
      }
    }
    out.push_back(std::move(v));
  }
  return out;
}

nlohmann::json min_steps_document(const ScenarioCatalog& catalog,
                                  const std::vector<TrialValidation>& results) {
  std::map<std::string, const TrialValidation*> by_id;
  for (const auto& r : results) by_id[r.id] = &r;
  json trials = json::array();
  for (const auto& t : catalog.trials()) {
    const MinStepsResult* computed = nullptr;
    if (auto it = by_id.find(t.id); it != by_id.end() && it->second->computed) {
      computed = &*it->second->computed;
    }
    if (!computed && t.min_steps) {
      trials.push_back({{"id", t.id},
                        {"min_steps", t.min_steps->min_steps},
                        {"method", t.min_steps->method},
                        {"fingerprint", t.min_steps->fingerprint},
                        {"plan", t.min_steps->plan_json}});
      continue;
    }
    if (!computed) continue;
    json steps = json::array();
    for (const auto& step : computed->plan.steps) {
      json s = json::object();
      for (const auto& [robot, skill] : step) s[robot] = to_string(skill);
      steps.push_back(s);
    }
    trials.push_back({{"id", t.id},
                      {"min_steps", computed->steps},
                      {"method", computed->method},
                      {"fingerprint", t.fingerprint},
                      {"plan", steps}});
  }
  return {{"kind", "min_steps"},
          {"format_version", 1},
          {"description",
           "Minimal step counts l_i of every trial, computed by `lipbench scenarios validate "
           "--update-min-steps` (exact search over joint actions in sync mode, see "
           "docs/minimal-steps.md); each plan is a reference plan of exactly min_steps rounds "
           "that the simulator executes to success. `fingerprint` hashes everything the value "
           "depends on; a mismatch marks the record stale."},
          {"trials", trials}};
}

nlohmann::json trial_summary_json(const Trial& t) {
  json j = {{"id", t.id},        {"experiment", t.experiment},
            {"env", t.env_name}, {"instruction_id", t.instruction_id},
            {"group", t.group},  {"constraint", t.constraint},
            {"text", t.text}};
  if (!t.level.empty()) j["level"] = t.level;
  j["min_steps"] = t.min_steps ? json(t.min_steps->min_steps) : json(nullptr);
  return j;
}

}  // namespace lipbench
