#include "scenarios/goal_parser.h"
#include "util/strings.h"

#include <algorithm>
#include <functional>
#include <optional>
#include <set>

namespace lipbench {

namespace {

using nlohmann::json;

/// Parses and binds atoms; every error is "source: path: message".
class GoalParser {
 public:
  explicit GoalParser(const GoalContext& context) : c_(context) {}

  Result<Goal> parse(const json& goal) {
    if (!goal.is_array()) return error(c_.path, "expected an array of goal atoms");
    if (goal.empty()) return error(c_.path, "a goal needs at least one atom");
    Goal out;
    for (std::size_t i = 0; i < goal.size(); ++i) {
      const std::string path = c_.path + "[" + std::to_string(i) + "]";
      auto atom = parse_atom(goal[i], path);
      if (!atom) return Unexpected<Error>{atom.error()};
      out.atoms.push_back(std::move(*atom));
    }
    return out;
  }

 private:
  Unexpected<Error> error(const std::string& path, const std::string& message) const {
    return fail(c_.source + ": " + path + ": " + message);
  }

  Result<std::string> string_at(const json& j, const std::string& path) const {
    if (!j.is_string()) return error(path, "expected a string");
    return j.get<std::string>();
  }

  Result<std::string> object_name(const json& j, const std::string& path) const {
    auto name = string_at(j, path);
    if (!name) return name;
    if (!c_.env.find_object(*name)) return error(path, "unknown object '" + *name + "'");
    return name;
  }

  Result<std::vector<std::string>> object_list(const json& j, const std::string& path,
                                               std::size_t min_size) const {
    if (!j.is_array()) return error(path, "expected an array of object names");
    if (j.size() < min_size) {
      return error(path, "expected at least " + std::to_string(min_size) + " objects");
    }
    std::vector<std::string> names;
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      auto name = object_name(j[i], p);
      if (!name) return Unexpected<Error>{name.error()};
      if (std::find(names.begin(), names.end(), *name) != names.end()) {
        return error(p, "object '" + *name + "' is listed twice");
      }
      names.push_back(*name);
    }
    return names;
  }

  Result<std::vector<std::string>> pair(const json& j, const std::string& path) const {
    if (!j.is_array() || j.size() != 2) return error(path, "expected an array of two names");
    std::vector<std::string> out;
    for (std::size_t i = 0; i < 2; ++i) {
      auto s = string_at(j[i], path + "[" + std::to_string(i) + "]");
      if (!s) return Unexpected<Error>{s.error()};
      out.push_back(*s);
    }
    return out;
  }

  Result<std::string> area_name(const json& j, const std::string& path) const {
    auto name = string_at(j, path);
    if (!name) return name;
    if (!c_.env.find_area(*name)) return error(path, "unknown area '" + *name + "'");
    return name;
  }

  /// The area of a spot: `area` when given (the spot must be on it), else the only area that has
  /// a spot of that name.
  Result<std::string> spot_area(const std::string& spot, const std::string& area,
                                const std::string& spot_path) const {
    if (!area.empty()) {
      const Area* a = c_.env.find_area(area);
      bool found = std::any_of(a->spots.begin(), a->spots.end(),
                               [&](const Spot& s) { return s.name == spot; });
      if (!found) return error(spot_path, "unknown spot '" + spot + "' on " + area);
      return area;
    }
    std::vector<std::string> areas;
    for (const auto& a : c_.env.areas) {
      for (const auto& s : a.spots) {
        if (s.name == spot) areas.push_back(a.name);
      }
    }
    if (areas.empty()) return error(spot_path, "unknown spot '" + spot + "'");
    if (areas.size() > 1) {
      return error(spot_path, "spot '" + spot + "' is ambiguous (on " + join(areas, " and ") +
                                  "): name the area");
    }
    return areas.front();
  }

  Status<> check_keys(const json& j, const std::string& path,
                      const std::set<std::string>& allowed) const {
    for (const auto& [key, value] : j.items()) {
      (void)value;
      if (!allowed.count(key)) return error(path + "." + key, "unknown field '" + key + "'");
    }
    return Ok{};
  }

  /// The common part of the atoms over a set of objects, {"objects", <second>[, "area"]}: checks
  /// the fields and returns the objects (at least `min_objects`) and the area ("" when not given).
  Result<std::pair<std::vector<std::string>, std::string>> object_set_atom(
      const json& value, const std::string& vpath, const std::string& second,
      std::size_t min_objects) const {
    if (!value.is_object()) {
      return error(vpath, "expected {\"objects\", \"" + second + "\"[, \"area\"]}");
    }
    if (auto ok = check_keys(value, vpath, {"objects", second, "area"}); !ok) {
      return Unexpected<Error>{ok.error()};
    }
    if (!value.contains("objects")) return error(vpath, "missing field \"objects\"");
    if (!value.contains(second)) return error(vpath, "missing field \"" + second + "\"");
    auto objects = object_list(value["objects"], vpath + ".objects", min_objects);
    if (!objects) return Unexpected<Error>{objects.error()};
    std::string area;
    if (value.contains("area")) {
      auto a = area_name(value["area"], vpath + ".area");
      if (!a) return Unexpected<Error>{a.error()};
      area = *a;
    }
    return std::pair{std::move(*objects), std::move(area)};
  }

  Status<> require_block(const std::string& object, const std::string& path) const {
    if (c_.env.find_object(object)->kind != ObjectKind::block) {
      return error(path, "'" + object + "' is a bowl; only blocks can stand on objects");
    }
    return Ok{};
  }

  Result<GoalAtom> parse_atom(const json& j, const std::string& path) const {
    if (!j.is_object() || j.empty()) {
      return error(path, "expected a goal atom object such as {\"on\": [object, target]}");
    }
    GoalAtom atom;
    atom.path = path;
    if (j.contains("stack")) return parse_stack(j, path);
    if (j.size() != 1) {
      return error(path,
                   "a goal atom has exactly one key (on, on_spot, in, stack, "
                   "distinct_spots, clockwise, counterclockwise, in_room)");
    }
    const std::string key = j.begin().key();
    const json& value = j.begin().value();
    const std::string vpath = path + "." + key;
    if (key == "on") {
      auto names = pair(value, vpath);
      if (!names) return Unexpected<Error>{names.error()};
      auto object = object_name(value[0], vpath + "[0]");
      if (!object) return Unexpected<Error>{object.error()};
      atom.objects = {*object};
      const std::string& target = (*names)[1];
      if (const ObjectSpec* support = c_.env.find_object(target)) {
        if (support->kind == ObjectKind::bowl) {
          return error(vpath + "[1]", "'" + target + "' is a bowl: use {\"in\": [object, bowl]}");
        }
        if (target == *object) return error(vpath + "[1]", "an object cannot be on itself");
        if (auto ok = require_block(*object, vpath + "[0]"); !ok)
          return Unexpected<Error>{ok.error()};
        atom.kind = GoalKind::on_object;
        atom.support = target;
        return atom;
      }
      auto area = spot_area(target, "", vpath + "[1]");
      if (!area) {
        bool known_spot = false;
        for (const auto& a : c_.env.areas) {
          for (const auto& s : a.spots) known_spot = known_spot || s.name == target;
        }
        if (!known_spot) {
          return error(vpath + "[1]", "unknown object or spot '" + target + "'");
        }
        return Unexpected<Error>{area.error()};
      }
      atom.kind = GoalKind::on_spot;
      atom.area = *area;
      atom.spots = {target};
      return atom;
    }
    if (key == "on_spot") {
      if (!value.is_object()) return error(vpath, "expected {\"object\", \"area\", \"spot\"}");
      if (auto ok = check_keys(value, vpath, {"object", "area", "spot"}); !ok) {
        return Unexpected<Error>{ok.error()};
      }
      for (const char* field : {"object", "area", "spot"}) {
        if (!value.contains(field)) {
          return error(vpath, std::string("missing field \"") + field + "\"");
        }
      }
      auto object = object_name(value["object"], vpath + ".object");
      if (!object) return Unexpected<Error>{object.error()};
      auto area = area_name(value["area"], vpath + ".area");
      if (!area) return Unexpected<Error>{area.error()};
      auto spot = string_at(value["spot"], vpath + ".spot");
      if (!spot) return Unexpected<Error>{spot.error()};
      auto checked = spot_area(*spot, *area, vpath + ".spot");
      if (!checked) return Unexpected<Error>{checked.error()};
      atom.kind = GoalKind::on_spot;
      atom.objects = {*object};
      atom.area = *area;
      atom.spots = {*spot};
      return atom;
    }
    if (key == "in") {
      auto names = pair(value, vpath);
      if (!names) return Unexpected<Error>{names.error()};
      auto object = object_name(value[0], vpath + "[0]");
      if (!object) return Unexpected<Error>{object.error()};
      auto bowl = object_name(value[1], vpath + "[1]");
      if (!bowl) return Unexpected<Error>{bowl.error()};
      if (c_.env.find_object(*bowl)->kind != ObjectKind::bowl) {
        return error(vpath + "[1]", "'" + *bowl + "' is not a bowl: use {\"on\": [object, block]}");
      }
      if (c_.env.find_object(*object)->kind != ObjectKind::block) {
        return error(vpath + "[0]", "'" + *object + "' is a bowl; only blocks go into bowls");
      }
      atom.kind = GoalKind::in_bowl;
      atom.objects = {*object};
      atom.support = *bowl;
      return atom;
    }
    if (key == "distinct_spots") {
      auto header = object_set_atom(value, vpath, "among", 1);
      if (!header) return Unexpected<Error>{header.error()};
      auto& [objects, area] = *header;
      const json& among = value["among"];
      if (!among.is_array() || among.empty()) {
        return error(vpath + ".among", "expected a non-empty array of spot names");
      }
      std::vector<std::string> spots;
      for (std::size_t i = 0; i < among.size(); ++i) {
        const std::string p = vpath + ".among[" + std::to_string(i) + "]";
        auto spot = string_at(among[i], p);
        if (!spot) return Unexpected<Error>{spot.error()};
        auto a = spot_area(*spot, area, p);
        if (!a) return Unexpected<Error>{a.error()};
        if (area.empty()) area = *a;
        if (std::find(spots.begin(), spots.end(), *spot) != spots.end()) {
          return error(p, "spot '" + *spot + "' is listed twice");
        }
        spots.push_back(*spot);
      }
      atom.kind = GoalKind::distinct_spots;
      atom.objects = objects;
      atom.area = area;
      atom.spots = spots;
      return atom;
    }
    if (key == "clockwise" || key == "counterclockwise") {
      auto header = object_set_atom(value, vpath, "start", 2);
      if (!header) return Unexpected<Error>{header.error()};
      auto& [objects, area] = *header;
      auto start = string_at(value["start"], vpath + ".start");
      if (!start) return Unexpected<Error>{start.error()};
      auto a = spot_area(*start, area, vpath + ".start");
      if (!a) return Unexpected<Error>{a.error()};
      auto ring_it = c_.clockwise_rings.find(*a);
      if (ring_it == c_.clockwise_rings.end() || ring_it->second.empty()) {
        return error(vpath, "area '" + *a + "' declares no clockwise ring of corners");
      }
      const auto& ring = ring_it->second;
      auto pos = std::find(ring.begin(), ring.end(), *start);
      if (pos == ring.end()) {
        return error(vpath + ".start", "spot '" + *start + "' is not on the clockwise ring of " +
                                           *a + " (" + join(ring) + ")");
      }
      if (objects.size() > ring.size()) {
        return error(vpath + ".objects", "more objects than corners on the ring of " + *a);
      }
      const auto n = static_cast<long>(ring.size());
      long index = pos - ring.begin();
      const long direction = key == "clockwise" ? 1 : -1;
      for (std::size_t i = 0; i < objects.size(); ++i) {
        atom.spots.push_back(ring[static_cast<std::size_t>(((index % n) + n) % n)]);
        index += direction;
      }
      atom.kind = key == "clockwise" ? GoalKind::clockwise : GoalKind::counterclockwise;
      atom.objects = objects;
      atom.area = *a;
      return atom;
    }
    if (key == "in_room") {
      auto names = pair(value, vpath);
      if (!names) return Unexpected<Error>{names.error()};
      auto object = object_name(value[0], vpath + "[0]");
      if (!object) return Unexpected<Error>{object.error()};
      const std::string& room = (*names)[1];
      bool known = std::any_of(c_.env.areas.begin(), c_.env.areas.end(),
                               [&](const Area& a) { return a.room == room; });
      if (!known) return error(vpath + "[1]", "unknown room '" + room + "'");
      atom.kind = GoalKind::in_room;
      atom.objects = {*object};
      atom.room = room;
      return atom;
    }
    return error(path + "." + key, "unknown goal atom '" + key +
                                       "' (expected on, on_spot, in, stack, distinct_spots, "
                                       "clockwise, counterclockwise or in_room)");
  }

  Result<GoalAtom> parse_stack(const json& j, const std::string& path) const {
    if (auto ok = check_keys(j, path, {"stack", "at", "area"}); !ok) {
      return Unexpected<Error>{ok.error()};
    }
    auto objects = object_list(j["stack"], path + ".stack", 2);
    if (!objects) return Unexpected<Error>{objects.error()};
    for (std::size_t i = 0; i < objects->size(); ++i) {
      auto ok = require_block((*objects)[i], path + ".stack[" + std::to_string(i) + "]");
      if (!ok) return Unexpected<Error>{ok.error()};
    }
    GoalAtom atom;
    atom.kind = GoalKind::stack;
    atom.path = path;
    atom.objects = *objects;
    std::string area;
    if (j.contains("area")) {
      auto a = area_name(j["area"], path + ".area");
      if (!a) return Unexpected<Error>{a.error()};
      area = *a;
    }
    if (j.contains("at")) {
      auto at = string_at(j["at"], path + ".at");
      if (!at) return Unexpected<Error>{at.error()};
      auto a = spot_area(*at, area, path + ".at");
      if (!a) return Unexpected<Error>{a.error()};
      atom.area = *a;
      atom.spots = {*at};
    } else if (!area.empty()) {
      return error(path + ".area", "\"area\" needs \"at\" (the spot of the stack's bottom)");
    }
    return atom;
  }

  const GoalContext& c_;
};

}  // namespace

Result<Goal> parse_goal(const nlohmann::json& goal, const GoalContext& context) {
  return GoalParser(context).parse(goal);
}

nlohmann::json goal_to_json(const Goal& goal) {
  json out = json::array();
  for (const auto& a : goal.atoms) {
    switch (a.kind) {
      case GoalKind::on_spot:
        out.push_back(
            {{"on_spot", {{"object", a.objects[0]}, {"area", a.area}, {"spot", a.spots[0]}}}});
        break;
      case GoalKind::on_object:
        out.push_back({{"on", {a.objects[0], a.support}}});
        break;
      case GoalKind::in_bowl:
        out.push_back({{"in", {a.objects[0], a.support}}});
        break;
      case GoalKind::stack: {
        json s = {{"stack", a.objects}};
        if (!a.spots.empty()) {
          s["at"] = a.spots[0];
          s["area"] = a.area;
        }
        out.push_back(s);
        break;
      }
      case GoalKind::distinct_spots:
        out.push_back(
            {{"distinct_spots", {{"objects", a.objects}, {"among", a.spots}, {"area", a.area}}}});
        break;
      case GoalKind::clockwise:
      case GoalKind::counterclockwise:
        out.push_back({{to_string(a.kind),
                        {{"objects", a.objects}, {"start", a.spots[0]}, {"area", a.area}}}});
        break;
      case GoalKind::in_room:
        out.push_back({{"in_room", {a.objects[0], a.room}}});
        break;
    }
  }
  return out;
}

namespace {

/// What the goal asks of one object, gathered over all atoms.
struct Requirement {
  std::optional<OnSpot> spot;          ///< a fixed spot
  std::string spot_path;               ///< atom that fixed it
  std::optional<std::string> support;  ///< a fixed support object
  std::string support_path;
  bool on_some_spot = false;  ///< must stand directly on some spot
  std::string on_some_spot_path;
  /// Must stand on one spot of each set ("area|spot" keys), with the atom that asked.
  std::vector<std::pair<std::set<std::string>, std::string>> spot_sets;
  std::optional<std::string> room;
  std::string room_path;
  bool clear = false;  ///< nothing may be on it (a stack's top)
  std::string clear_path;
};

std::string spot_key(const OnSpot& s) { return s.area + "|" + s.spot; }

}  // namespace

Status<> check_goal_consistency(const Goal& goal, const Environment& env,
                                const std::string& source) {
  std::map<std::string, Requirement> req;
  auto contradiction = [&](const std::string& path, const std::string& message) -> Status<> {
    return fail(source + ": " + path + ": contradictory goal: " + message);
  };
  auto set_spot = [&](const std::string& object, const OnSpot& spot,
                      const std::string& path) -> Status<> {
    Requirement& r = req[object];
    if (r.spot && !(*r.spot == spot)) {
      return contradiction(path, object + " must be on " + spot_text(spot.area, spot.spot) +
                                     " and on " + spot_text(r.spot->area, r.spot->spot) + " (" +
                                     r.spot_path + ")");
    }
    r.spot = spot;
    r.spot_path = path;
    return Ok{};
  };
  auto set_support = [&](const std::string& object, const std::string& support,
                         const std::string& path) -> Status<> {
    Requirement& r = req[object];
    if (r.support && *r.support != support) {
      return contradiction(path, object + " must be on " + support + " and on " + *r.support +
                                     " (" + r.support_path + ")");
    }
    r.support = support;
    r.support_path = path;
    return Ok{};
  };
  for (const auto& a : goal.atoms) {
    Status<> st = Ok{};
    switch (a.kind) {
      case GoalKind::on_spot:
        st = set_spot(a.objects[0], {a.area, a.spots[0]}, a.path);
        break;
      case GoalKind::on_object:
      case GoalKind::in_bowl:
        st = set_support(a.objects[0], a.support, a.path);
        break;
      case GoalKind::clockwise:
      case GoalKind::counterclockwise:
        for (std::size_t i = 0; i < a.objects.size() && st; ++i) {
          st = set_spot(a.objects[i], {a.area, a.spots[i]}, a.path);
        }
        break;
      case GoalKind::stack:
        if (!a.spots.empty()) {
          st = set_spot(a.objects[0], {a.area, a.spots[0]}, a.path);
        } else {
          req[a.objects[0]].on_some_spot = true;
          req[a.objects[0]].on_some_spot_path = a.path;
        }
        for (std::size_t i = 1; i < a.objects.size() && st; ++i) {
          st = set_support(a.objects[i], a.objects[i - 1], a.path);
        }
        req[a.objects.back()].clear = true;
        req[a.objects.back()].clear_path = a.path;
        break;
      case GoalKind::distinct_spots: {
        std::set<std::string> spots;
        for (const auto& s : a.spots) spots.insert(spot_key({a.area, s}));
        for (const auto& o : a.objects) req[o].spot_sets.push_back({spots, a.path});
        if (a.objects.size() > a.spots.size()) {
          return contradiction(a.path, std::to_string(a.objects.size()) + " objects on " +
                                           std::to_string(a.spots.size()) + " different spots");
        }
        break;
      }
      case GoalKind::in_room: {
        Requirement& r = req[a.objects[0]];
        if (r.room && *r.room != a.room) {
          return contradiction(a.path, a.objects[0] + " must end in the " + a.room +
                                           " and in the " + *r.room + " (" + r.room_path + ")");
        }
        r.room = a.room;
        r.room_path = a.path;
        break;
      }
    }
    if (!st) return st;
  }

  // Per object: a fixed spot against a support, set membership, a room.
  for (const auto& [object, r] : req) {
    if (r.spot && r.support) {
      return contradiction(r.support_path,
                           object + " must be on " + *r.support + " and directly on " +
                               spot_text(r.spot->area, r.spot->spot) + " (" + r.spot_path + ")");
    }
    if (r.on_some_spot && r.support) {
      return contradiction(r.support_path, object + " must be on " + *r.support +
                                               " and directly on a spot (" + r.on_some_spot_path +
                                               ")");
    }
    if (r.support) {
      const ObjectSpec* spec = env.find_object(object);
      if (spec && spec->kind == ObjectKind::bowl) {
        return contradiction(r.support_path, object + " is a bowl and can only stand on a spot");
      }
    }
    for (std::size_t i = 0; i < r.spot_sets.size(); ++i) {
      const auto& [set, path] = r.spot_sets[i];
      if (r.support) {
        return contradiction(path, object + " must be directly on a spot and on " + *r.support +
                                       " (" + r.support_path + ")");
      }
      if (r.spot && !set.count(spot_key(*r.spot))) {
        return contradiction(path, object + " must be on " + spot_text(r.spot->area, r.spot->spot) +
                                       " (" + r.spot_path + "), which is not among the spots");
      }
      for (std::size_t k = 0; k < i; ++k) {
        const auto& other = r.spot_sets[k].first;
        bool meet = std::any_of(set.begin(), set.end(),
                                [&](const std::string& s) { return other.count(s) > 0; });
        if (!meet) {
          return contradiction(path, object + " must be among two sets of spots that share none (" +
                                         r.spot_sets[k].second + ")");
        }
      }
    }
  }

  // Spots and blocks hold one object each; bowls hold up to bowl_capacity blocks.
  std::map<std::string, std::pair<std::string, std::string>> spot_owner;  // "area|spot"
  std::map<std::string, std::vector<std::string>> carried;                // support -> objects
  for (const auto& [object, r] : req) {
    if (r.spot) {
      const std::string key = spot_key(*r.spot);
      auto [it, fresh] = spot_owner.insert({key, {object, r.spot_path}});
      if (!fresh) {
        return contradiction(r.spot_path, object + " and " + it->second.first +
                                              " must both stand on " +
                                              spot_text(r.spot->area, r.spot->spot));
      }
    }
    if (r.support) carried[*r.support].push_back(object);
  }
  for (const auto& [support, objects] : carried) {
    const ObjectSpec* spec = env.find_object(support);
    const Requirement* sr = req.count(support) ? &req.at(support) : nullptr;
    const std::string& path = req.at(objects.back()).support_path;
    if (spec->kind == ObjectKind::block && objects.size() > 1) {
      return contradiction(path, objects[0] + " and " + objects[1] + " must both be on " + support);
    }
    if (spec->kind == ObjectKind::bowl &&
        static_cast<int>(objects.size()) > env.physics.bowl_capacity) {
      return contradiction(path, "more blocks in " + support + " than it holds");
    }
    if (sr && sr->clear) {
      return contradiction(path, objects[0] + " must be on " + support + ", the top of a stack (" +
                                     sr->clear_path + ")");
    }
    if (spec->kind == ObjectKind::block && sr && sr->support) {
      const ObjectSpec* below = env.find_object(*sr->support);
      if (below && below->kind == ObjectKind::bowl) {
        return contradiction(path, objects[0] + " must be on " + support + ", which must be in " +
                                       *sr->support + " (blocks in a bowl cannot be stacked on)");
      }
    }
  }

  // Support chains: no cycles; the room of a chain's fixed spot agrees with rooms asked for.
  for (const auto& [object, r] : req) {
    std::set<std::string> seen{object};
    std::string current = object;
    std::optional<std::string> chain_room;
    while (true) {
      auto it = req.find(current);
      if (it == req.end()) break;
      if (it->second.spot) {
        chain_room = env.find_area(it->second.spot->area)->room;
        break;
      }
      if (!it->second.support) break;
      current = *it->second.support;
      if (!seen.insert(current).second) {
        return contradiction(r.support_path, "the objects " + object +
                                                 " rests on lead back to it (a support cycle)");
      }
    }
    std::optional<std::string> set_room;
    for (const auto& [set, path] : r.spot_sets) {
      (void)path;
      const std::string& key = *set.begin();
      set_room = env.find_area(key.substr(0, key.find('|')))->room;
    }
    if (r.room && chain_room && *r.room != *chain_room) {
      return contradiction(r.room_path, object + " must end in the " + *r.room +
                                            " but must rest on a spot in the " + *chain_room);
    }
    if (r.room && set_room && *r.room != *set_room) {
      return contradiction(r.room_path, object + " must end in the " + *r.room +
                                            " but must stand on a spot in the " + *set_room);
    }
  }

  // Distinct spots: the objects of each atom can take pairwise different spots of its set that no
  // other object must take (a small matching, solved by trying assignments).
  for (const auto& a : goal.atoms) {
    if (a.kind != GoalKind::distinct_spots) continue;
    std::vector<std::vector<std::string>> options;
    for (const auto& object : a.objects) {
      std::vector<std::string> mine;
      const Requirement& r = req.at(object);
      for (const auto& s : a.spots) {
        const std::string key = spot_key({a.area, s});
        auto owner = spot_owner.find(key);
        if (owner != spot_owner.end() && owner->second.first != object) continue;
        if (r.spot && !(r.spot->area == a.area && r.spot->spot == s)) continue;
        mine.push_back(s);
      }
      options.push_back(mine);
    }
    std::set<std::string> taken;
    std::function<bool(std::size_t)> assign = [&](std::size_t i) {
      if (i == options.size()) return true;
      for (const auto& s : options[i]) {
        if (taken.count(s)) continue;
        taken.insert(s);
        if (assign(i + 1)) return true;
        taken.erase(s);
      }
      return false;
    };
    if (!assign(0)) {
      return contradiction(a.path, "the objects cannot take different spots among " +
                                       join(a.spots) + " while other atoms hold");
    }
  }
  return Ok{};
}

}  // namespace lipbench
