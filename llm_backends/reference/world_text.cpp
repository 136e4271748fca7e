#include "llm_backends/reference/world_text.h"

#include <algorithm>
#include <array>
#include <sstream>

#include "util/strings.h"

namespace lipbench::llm::reference {

namespace {

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    auto b = item.find_first_not_of(' ');
    auto e = item.find_last_not_of(' ');
    if (b != std::string::npos) items.push_back(item.substr(b, e - b + 1));
  }
  return items;
}

bool is_space(char c) { return kWhitespace.find(c) != std::string_view::npos; }

/// True when `text` holds `word` at `at`.
bool has_at(std::string_view text, std::size_t at, std::string_view word) {
  return text.substr(std::min(at, text.size()), word.size()) == word;
}

/// The end of the run of characters of `chars` that starts at `at`.
std::size_t run_end(std::string_view text, std::size_t at, std::string_view chars) {
  while (at < text.size() && chars.find(text[at]) != std::string_view::npos) ++at;
  return at;
}

/// The position of `literal` in `text` at or before `at` (npos when `at` is npos or there is
/// none).
std::size_t last_at_or_before(std::string_view text, std::string_view literal, std::size_t at) {
  return at == std::string_view::npos ? at : text.rfind(literal, at);
}

/// The name of a line "- NAME: REST" whose REST starts with `rest` (NAME has no white space),
/// and where REST starts; std::nullopt for other lines.
std::optional<std::pair<std::string_view, std::size_t>> named_line(std::string_view line,
                                                                   std::string_view rest) {
  if (!has_at(line, 0, "- ")) return std::nullopt;
  std::size_t end = 2;
  while (end < line.size() && !is_space(line[end])) ++end;
  // The name is the word before ": ": the word's last character is the colon.
  if (end < 4 || line[end - 1] != ':' || !has_at(line, end, " ") || !has_at(line, end + 1, rest))
    return std::nullopt;
  return std::pair{line.substr(2, end - 3), end + 1 + rest.size()};
}

}  // namespace

std::optional<ArmLine> read_arm_line(std::string_view line, std::string_view after_reach,
                                     const std::function<bool(std::size_t)>& rest_reads) {
  const auto named = named_line(line, "robot arm at the ");
  if (!named) return std::nullopt;
  const std::size_t area_begin = named->second;
  // The area runs to the last ", base at (" after which the rest of the line reads.
  static constexpr std::string_view base = ", base at (";
  for (auto at = line.rfind(base); at != std::string_view::npos && at > area_begin;
       at = line.rfind(base, at - 1)) {
    const std::size_t x = at + base.size(), x_end = run_end(line, x, "-0123456789.");
    // The area, as the regular expression's '.' reads it, holds no line break.
    if (line.substr(area_begin, at - area_begin).find_first_of("\r\n") != std::string_view::npos)
      continue;
    if (x_end == x || !has_at(line, x_end, ", ")) continue;
    const std::size_t y = x_end + 2, y_end = run_end(line, y, "-0123456789.");
    if (y_end == y || !has_at(line, y_end, ") m, reach ")) continue;
    const std::size_t d = y_end + 11, d_end = run_end(line, d, "0123456789.");
    if (d_end == d || !has_at(line, d_end, after_reach)) continue;
    if (!rest_reads(d_end + after_reach.size())) continue;
    return ArmLine{named->first,
                   line.substr(area_begin, at - area_begin),
                   line.substr(x, x_end - x),
                   line.substr(y, y_end - y),
                   d_end + after_reach.size(),
                   line.substr(d, d_end - d)};
  }
  return std::nullopt;
}

namespace {

/// An area line "- NAME (in the ROOM). Spots: S1, S2.": the area with its room and spots text.
std::optional<std::array<std::string_view, 3>> area_line(std::string_view line) {
  static constexpr std::string_view room = " (in the ", spots = "). Spots: ";
  const std::size_t n = line.size();
  if (!has_at(line, 0, "- ") || n < 2 + 1 + room.size() + 1 + spots.size() + 1 ||
      line.back() != '.')
    return std::nullopt;
  // Each part as long as the rest allows: the last "). Spots: " before the final period, and
  // the last " (in the " that leaves the room a character.
  const std::size_t spots_at = line.rfind(spots, n - 1 - spots.size());
  if (spots_at == std::string_view::npos || spots_at < room.size() + 1) return std::nullopt;
  const std::size_t room_at = line.rfind(room, spots_at - room.size() - 1);
  if (room_at == std::string_view::npos || room_at < 3) return std::nullopt;
  return std::array{line.substr(2, room_at - 2),
                    line.substr(room_at + room.size(), spots_at - room_at - room.size()),
                    line.substr(spots_at + spots.size(), n - 1 - spots_at - spots.size())};
}

/// A mobile robot line "- NAME: mobile robot at the AREA, carries up to K objects, carrying
/// WHAT. ...": its name, area and capacity.
std::optional<std::array<std::string_view, 3>> mobile_line(std::string_view line) {
  const auto named = named_line(line, "mobile robot at the ");
  if (!named) return std::nullopt;
  const std::size_t area_begin = named->second;
  static constexpr std::string_view carries = ", carries up to ", carrying = " objects, carrying ";
  for (auto at = line.rfind(carries); at != std::string_view::npos && at > area_begin;
       at = line.rfind(carries, at - 1)) {
    const std::size_t k = at + carries.size(), k_end = run_end(line, k, "0123456789");
    if (k_end == k || !has_at(line, k_end, carrying)) continue;
    // What it carries is the shortest text before ". ".
    if (line.find(". ", k_end + carrying.size() + 1) == std::string_view::npos) continue;
    return std::array{named->first, line.substr(area_begin, at - area_begin),
                      line.substr(k, k_end - k)};
  }
  return std::nullopt;
}

/// An object line "- NAME: on|in WHERE." with an optional sentence after it: the name, "on" or
/// "in", where, and the sentence (std::nullopt when there is none).
struct ObjectLine {
  std::string_view name, relation, where;
  std::string_view rest;
};

std::optional<ObjectLine> object_line(std::string_view line) {
  if (!has_at(line, 0, "- ")) return std::nullopt;
  const std::size_t word_end = run_end(line, 2, "abcdefghijklmnopqrstuvwxyz");
  if (word_end == 2 || !has_at(line, word_end, " ")) return std::nullopt;
  std::size_t i = word_end + 1;
  if (has_at(line, i, "block: ")) {
    i += 7;
  } else if (has_at(line, i, "bowl: ")) {
    i += 6;
  } else {
    return std::nullopt;
  }
  ObjectLine object;
  object.name = line.substr(2, i - 4);
  if (!has_at(line, i, "on ") && !has_at(line, i, "in ")) return std::nullopt;
  object.relation = line.substr(i, 2);
  const std::size_t where = i + 3;
  // Where is the shortest text before a period that ends the line or precedes a space.
  for (auto dot = line.find('.', where + 1); dot != std::string_view::npos;
       dot = line.find('.', dot + 1)) {
    if (dot + 1 == line.size() || line[dot + 1] == ' ') {
      object.where = line.substr(where, dot - where);
      if (dot + 1 < line.size()) object.rest = line.substr(dot + 2);
      return object;
    }
  }
  return std::nullopt;
}

/// The reachability sentence "Reachable by A, B; graspable by C." in `rest`: who reaches and
/// who may grasp; std::nullopt when there is none.
std::optional<std::pair<std::string_view, std::string_view>> access_sentence(
    std::string_view rest) {
  static constexpr std::string_view reachable = "Reachable by ", graspable = "; graspable by ";
  const std::size_t at = rest.find(reachable);
  const std::size_t last_dot = rest.rfind('.');
  if (at == std::string_view::npos || last_dot == std::string_view::npos ||
      last_dot < graspable.size() + 1)
    return std::nullopt;
  const std::size_t begin = at + reachable.size();
  const std::size_t mid = last_at_or_before(rest, graspable, last_dot - graspable.size() - 1);
  if (mid == std::string_view::npos || mid < begin + 1) return std::nullopt;
  return std::pair{rest.substr(begin, mid - begin),
                   rest.substr(mid + graspable.size(), last_dot - mid - graspable.size())};
}

}  // namespace

const TextArea* TextWorld::area(const std::string& name) const {
  for (const auto& a : areas) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

const TextObject* TextWorld::object(const std::string& name) const {
  for (const auto& o : objects) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

TextObject* TextWorld::object(const std::string& name) {
  return const_cast<TextObject*>(static_cast<const TextWorld*>(this)->object(name));
}

const TextRobot* TextWorld::robot(const std::string& name) const {
  for (const auto& r : robots) {
    if (r.name == name) return &r;
  }
  return nullptr;
}

std::string TextWorld::area_of(const std::string& name) const {
  const TextObject* o = object(name);
  for (int guard = 0; o && guard <= static_cast<int>(objects.size()); ++guard) {
    switch (o->location.kind) {
      case TextLocation::Kind::spot:
        return o->location.area;
      case TextLocation::Kind::robot: {
        const TextRobot* r = robot(o->location.name);
        return r ? r->area : "";
      }
      case TextLocation::Kind::object:
        o = object(o->location.name);
        break;
    }
  }
  return "";
}

std::optional<std::string> TextWorld::at_spot(const std::string& area,
                                              const std::string& spot) const {
  for (const auto& o : objects) {
    if (o.location.kind == TextLocation::Kind::spot && o.location.area == area &&
        o.location.name == spot) {
      return o.name;
    }
  }
  return std::nullopt;
}

std::vector<std::string> TextWorld::on_top_of(const std::string& name) const {
  std::vector<std::string> result;
  for (const auto& o : objects) {
    if (o.location.kind == TextLocation::Kind::object && o.location.name == name) {
      result.push_back(o.name);
    }
  }
  return result;
}

bool TextWorld::area_has_arm(const std::string& name) const {
  return std::any_of(robots.begin(), robots.end(),
                     [&](const TextRobot& r) { return r.arm && r.area == name; });
}

std::size_t world_entities(std::string_view observation) {
  enum class Section { none, areas, listed } section = Section::none;
  std::size_t count = 0;
  for (std::size_t begin = 0; begin < observation.size();) {
    const std::size_t end = std::min(observation.find('\n', begin), observation.size());
    std::string_view line = observation.substr(begin, end - begin);
    begin = end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line == "Areas:") {
      section = Section::areas;
    } else if (line == "Robots:" || line == "Objects:") {
      section = Section::listed;
    } else if (!has_at(line, 0, "- ")) {
      section = Section::none;
    } else if (section == Section::listed) {
      ++count;
    } else if (section == Section::areas) {
      if (const auto parts = area_line(line)) count += split_list(std::string((*parts)[2])).size();
    }
  }
  return count;
}

Result<TextWorld> parse_world_text(const std::string& text) {
  TextWorld world;
  enum class Section { none, areas, robots, objects } section = Section::none;
  bool saw_objects = false;
  const std::string_view all(text);
  for (std::size_t begin = 0; begin < all.size();) {
    const std::size_t end = std::min(all.find('\n', begin), all.size());
    std::string_view line = all.substr(begin, end - begin);
    begin = end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line == "Areas:") {
      section = Section::areas;
      continue;
    }
    if (line == "Robots:") {
      section = Section::robots;
      continue;
    }
    if (line == "Objects:") {
      section = Section::objects;
      saw_objects = true;
      continue;
    }
    // Every line this reads is "- " and text without a line break.
    if (!has_at(line, 0, "- ") || line.find('\r') != std::string_view::npos) continue;
    if (section == Section::areas) {
      const auto parts = area_line(line);
      if (!parts) continue;
      TextArea area{std::string((*parts)[0]), std::string((*parts)[1]), {}, {}};
      for (auto spot : split_list(std::string((*parts)[2]))) {
        const std::string marker = " (handover)";
        if (spot.size() > marker.size() &&
            spot.compare(spot.size() - marker.size(), marker.size(), marker) == 0) {
          spot.resize(spot.size() - marker.size());
          area.handovers.push_back(spot);
        }
        area.spots.push_back(spot);
      }
      world.areas.push_back(area);
    } else if (section == Section::robots) {
      static constexpr std::string_view grasps = " m. It can grasp ";
      if (const auto arm = read_arm_line(line, grasps, [&](std::size_t rest) {
            return rest + 1 < line.size() && line.back() == '.';
          })) {
        TextRobot robot = arm->robot();
        std::string grasp(line.substr(arm->rest, line.size() - 1 - arm->rest));
        const std::string only = "only ";
        if (grasp.rfind(only, 0) == 0) {
          grasp = grasp.substr(only.size());
          if (auto at = grasp.rfind(" objects"); at != std::string::npos) grasp.resize(at);
          robot.allowed_colours = split_list(grasp);
        }
        world.robots.push_back(robot);
      } else if (const auto mobile = mobile_line(line)) {
        world.robots.push_back({std::string((*mobile)[0]),
                                false,
                                std::string((*mobile)[1]),
                                {},
                                0,
                                0,
                                std::stoi(std::string((*mobile)[2]))});
      }
    } else if (section == Section::objects) {
      const auto line_parts = object_line(line);
      if (!line_parts) continue;
      TextObject object;
      object.name = std::string(line_parts->name);
      const std::string where(line_parts->where);
      if (auto comma = where.find(", ");
          comma != std::string::npos && line_parts->relation == "on") {
        object.location = {TextLocation::Kind::spot, where.substr(0, comma),
                           where.substr(comma + 2)};
      } else {
        object.location = {TextLocation::Kind::object, "", where};
      }
      if (const auto access = access_sentence(line_parts->rest)) {
        object.reachable_by = split_list(std::string(access->first));
        if (access->second != "no robot")
          object.graspable_by = split_list(std::string(access->second));
      }
      world.objects.push_back(object);
    }
  }
  if (!saw_objects) return fail("the observation has no \"Objects:\" section");
  // Supports that are robots, not objects, are robot locations.
  for (auto& o : world.objects) {
    if (o.location.kind == TextLocation::Kind::object && world.robot(o.location.name)) {
      o.location.kind = TextLocation::Kind::robot;
    }
  }
  return world;
}

}  // namespace lipbench::llm::reference
