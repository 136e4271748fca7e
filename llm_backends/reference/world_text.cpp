#include "llm_backends/reference/world_text.h"

#include <algorithm>
#include <regex>
#include <sstream>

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

Result<TextWorld> parse_world_text(const std::string& text) {
  static const std::regex area_line(R"(^- (.+) \(in the (.+)\)\. Spots: (.*)\.$)");
  static const std::regex arm_line(
      R"(^- (\S+): robot arm at the (.+), base at \(([-0-9.]+), ([-0-9.]+)\) m, reach [0-9.]+ m\. It can grasp (.+)\.$)");
  static const std::regex mobile_line(
      R"(^- (\S+): mobile robot at the (.+), carries up to (\d+) objects, carrying (.+?)\. .*$)");
  // The sentence after the location (reachability) is optional: SMART-LLM's prompts leave it out.
  static const std::regex object_line(R"(^- ([a-z]+ (?:block|bowl)): (on|in) (.+?)\.(?: (.*))?$)");
  static const std::regex access(R"(Reachable by (.+); graspable by (.+)\.)");
  TextWorld world;
  enum class Section { none, areas, robots, objects } section = Section::none;
  bool saw_objects = false;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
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
    if (line.rfind("- ", 0) != 0) continue;
    std::smatch m;
    if (section == Section::areas && std::regex_match(line, m, area_line)) {
      TextArea area{m[1], m[2], {}, {}};
      for (auto spot : split_list(m[3])) {
        const std::string marker = " (handover)";
        if (spot.size() > marker.size() &&
            spot.compare(spot.size() - marker.size(), marker.size(), marker) == 0) {
          spot.resize(spot.size() - marker.size());
          area.handovers.push_back(spot);
        }
        area.spots.push_back(spot);
      }
      world.areas.push_back(area);
    } else if (section == Section::robots && std::regex_match(line, m, arm_line)) {
      TextRobot robot{m[1], true, m[2], {}, std::stod(m[3]), std::stod(m[4]), 0};
      std::string grasp = m[5];
      const std::string only = "only ";
      if (grasp.rfind(only, 0) == 0) {
        grasp = grasp.substr(only.size());
        if (auto at = grasp.rfind(" objects"); at != std::string::npos) grasp.resize(at);
        robot.allowed_colours = split_list(grasp);
      }
      world.robots.push_back(robot);
    } else if (section == Section::robots && std::regex_match(line, m, mobile_line)) {
      world.robots.push_back({m[1], false, m[2], {}, 0, 0, std::stoi(m[3])});
    } else if (section == Section::objects && std::regex_match(line, m, object_line)) {
      TextObject object;
      object.name = m[1];
      const std::string where = m[3];
      if (auto comma = where.find(", "); comma != std::string::npos && m[2] == "on") {
        object.location = {TextLocation::Kind::spot, where.substr(0, comma),
                           where.substr(comma + 2)};
      } else {
        object.location = {TextLocation::Kind::object, "", where};
      }
      std::smatch a;
      const std::string rest = m[4];
      if (std::regex_search(rest, a, access)) {
        object.reachable_by = split_list(a[1]);
        if (a[2] != "no robot") object.graspable_by = split_list(a[2]);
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
