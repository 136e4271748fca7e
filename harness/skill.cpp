#include "harness/skill.h"
#include "util/strings.h"

#include <algorithm>
#include <cctype>
#include <set>

namespace lipbench {

std::string to_string(const Skill& skill) {
  switch (skill.kind) {
    case SkillKind::pick_and_place:
      return "pick_and_place(" + skill.object + ", " + skill.target + ")";
    case SkillKind::transport:
      return "transport(" + skill.object + ", " + skill.target + ")";
    case SkillKind::stay:
      return "stay()";
    case SkillKind::done:
      return "done()";
  }
  return "";
}

namespace {

constexpr std::string_view kExpectedForms =
    "expected pick_and_place(<object>, <target>), transport(<object>, <area>), stay() or done()";

/// Collapses runs of inner whitespace to one space.
std::string normalize_name(std::string_view s) {
  std::string out;
  bool space = false;
  for (char c : trim(s)) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      space = true;
      continue;
    }
    if (space && !out.empty()) out += ' ';
    space = false;
    out += c;
  }
  return out;
}

std::string quoted_excerpt(std::string_view text) {
  constexpr std::size_t kMax = 80;
  std::string shown(text.substr(0, kMax));
  for (char& c : shown) {
    if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
  }
  return "'" + shown + (text.size() > kMax ? "...'" : "'");
}

}  // namespace

Result<Skill> parse_skill(std::string_view text) {
  std::string_view s = trim(text);
  auto open = s.find('(');
  if (open == std::string_view::npos || s.empty() || s.back() != ')') {
    return fail(std::string(kExpectedForms) + ", got " + quoted_excerpt(text));
  }
  std::string name = normalize_name(s.substr(0, open));
  std::string_view inner = s.substr(open + 1, s.size() - open - 2);
  if (inner.find_first_of("()") != std::string_view::npos) {
    return fail(std::string(kExpectedForms) + ", got nested parentheses in " +
                quoted_excerpt(text));
  }
  std::vector<std::string> args;
  if (!trim(inner).empty()) {
    std::size_t start = 0;
    while (true) {
      auto comma = inner.find(',', start);
      args.push_back(normalize_name(inner.substr(start, comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
  }
  auto arity = [&](std::size_t n) -> Status<> {
    if (args.size() != n) {
      return fail(name + " takes " + std::to_string(n) + " argument" + (n == 1 ? "" : "s") +
                  ", got " + std::to_string(args.size()) + " in " + quoted_excerpt(text));
    }
    for (const auto& a : args) {
      if (a.empty()) return fail("empty argument in " + quoted_excerpt(text));
    }
    return Ok{};
  };
  SkillKind kind;
  std::size_t expected_args;
  if (name == "pick_and_place") {
    kind = SkillKind::pick_and_place;
    expected_args = 2;
  } else if (name == "transport") {
    kind = SkillKind::transport;
    expected_args = 2;
  } else if (name == "stay") {
    kind = SkillKind::stay;
    expected_args = 0;
  } else if (name == "done") {
    kind = SkillKind::done;
    expected_args = 0;
  } else {
    return fail(std::string(kExpectedForms) + ", got unknown skill " + quoted_excerpt(name));
  }
  if (auto st = arity(expected_args); !st) return Unexpected<Error>{st.error()};
  Skill skill{kind, "", ""};
  if (expected_args == 2) {
    skill.object = args[0];
    skill.target = args[1];
  }
  return skill;
}

Status<> check_skill_names(const Environment& env, const Skill& skill) {
  if (skill.is_idle()) return Ok{};
  if (!env.find_object(skill.object)) return fail("unknown object '" + skill.object + "'");
  if (skill.kind == SkillKind::transport) {
    if (!env.find_area(skill.target)) return fail("unknown area '" + skill.target + "'");
    return Ok{};
  }
  if (env.find_object(skill.target)) return Ok{};
  for (const auto& area : env.areas) {
    for (const auto& spot : area.spots) {
      if (spot.name == skill.target) return Ok{};
    }
  }
  return fail("unknown target '" + skill.target + "' (not an object or a spot)");
}

std::vector<Skill> enumerate_skill_set(const Environment& env) {
  Geometry geometry(env);
  std::vector<std::string> spot_names;
  std::set<std::string> seen;
  for (const auto& area : env.areas) {
    for (const auto& spot : area.spots) {
      bool reachable = std::any_of(env.arms.begin(), env.arms.end(), [&](const ArmSpec& arm) {
        return geometry.arm_reaches(arm, area.name, geometry.spot_position(area.name, spot.name));
      });
      if (reachable && seen.insert(spot.name).second) spot_names.push_back(spot.name);
    }
  }
  std::vector<Skill> skills;
  for (const auto& object : env.objects) {
    for (const auto& spot : spot_names)
      skills.push_back(Skill::pick_and_place(object.name(), spot));
    if (object.kind == ObjectKind::bowl) continue;
    for (const auto& support : env.objects) {
      if (support.name() != object.name()) {
        skills.push_back(Skill::pick_and_place(object.name(), support.name()));
      }
    }
  }
  if (!env.mobiles.empty()) {
    for (const auto& object : env.objects) {
      for (const auto& area : env.areas)
        skills.push_back(Skill::transport(object.name(), area.name));
    }
  }
  skills.push_back(Skill::stay());
  skills.push_back(Skill::done());
  return skills;
}

}  // namespace lipbench
