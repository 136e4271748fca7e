#include "planners/roco/roco_parser.h"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <tuple>

#include "harness/rules.h"
#include "util/strings.h"
#include "util/text_scanner.h"

namespace lipbench::roco {

namespace {

/// A line without surrounding blanks and Markdown emphasis (and a trailing full stop).
std::string strip_markup(std::string_view s) {
  return std::string(trim_right(trim_left(s, " \t\r*`"), " \t\r*`."));
}

/// The robot and the skill text of an action line "NAME <robot> ACTION <skill>" (the keywords in
/// upper case, separated by white space; the skill text runs to the end of the line and holds no
/// carriage return); nullopt when the line is not of that form.
std::optional<std::pair<std::string_view, std::string_view>> action_line_parts(
    std::string_view line) {
  TextScanner s(line);
  if (!s.consume("NAME") || s.skip() == 0) return std::nullopt;
  const std::string_view robot =
      s.take_while([](unsigned char c) { return kWhitespace.find(c) == std::string_view::npos; });
  if (robot.empty() || s.skip() == 0 || !s.consume("ACTION") || s.skip() == 0) return std::nullopt;
  const std::string_view skill = s.rest();
  if (skill.empty() || skill.find_first_of("\r\n") != std::string_view::npos) return std::nullopt;
  return std::pair{robot, skill};
}

}  // namespace

bool declares_done(const std::string& reply) {
  if (reply.find("EXECUTE") != std::string::npos) return false;
  std::istringstream lines(reply);
  std::string line;
  while (std::getline(lines, line)) {
    if (strip_markup(line) == "DONE") return true;
  }
  return false;
}

Result<std::map<std::string, Skill>> parse_execute_block(const std::string& reply,
                                                         const Environment& env,
                                                         const std::vector<std::string>& robots) {
  auto at = reply.rfind("EXECUTE");
  if (at == std::string::npos) return fail("the reply has no EXECUTE block");
  std::istringstream lines(reply.substr(at + 7));
  std::map<std::string, Skill> actions;
  std::vector<std::string> problems;
  std::string line;
  while (std::getline(lines, line)) {
    std::string t = strip_markup(line);
    if (t.empty()) {
      if (!actions.empty()) break;
      continue;
    }
    const auto parts = action_line_parts(t);
    if (!parts) {
      if (!actions.empty()) break;
      problems.push_back("Line '" + t.substr(0, 80) +
                         "' is not of the form NAME <robot> ACTION <skill>");
      continue;
    }
    const std::string robot(parts->first);
    if (std::find(robots.begin(), robots.end(), robot) == robots.end()) {
      problems.push_back("Robot " + robot + " does not exist");
      continue;
    }
    if (actions.count(robot)) {
      problems.push_back("Robot " + robot + " appears more than once");
      continue;
    }
    auto skill = parse_skill(std::string(parts->second));
    if (!skill) {
      problems.push_back("Action of " + robot + " is not a known skill: " + skill.error().message);
      continue;
    }
    if (skill->kind == SkillKind::done) *skill = Skill::stay();
    if (auto names = check_skill_names(env, *skill); !names) {
      std::string message = names.error().message;
      if (message.rfind("unknown object '", 0) == 0) {
        message = "Object " + message.substr(16, message.size() - 17) + " does not exist";
      }
      problems.push_back("Action of " + robot + ": " + message);
      continue;
    }
    actions[robot] = *skill;
  }
  for (const auto& robot : robots) {
    if (!actions.count(robot) &&
        std::none_of(problems.begin(), problems.end(),
                     [&](const std::string& p) { return p.find(robot) != std::string::npos; })) {
      problems.push_back("Robot " + robot + " has no action");
    }
  }
  if (!problems.empty()) {
    std::string text;
    for (const auto& p : problems) text += (text.empty() ? "" : "\n") + p;
    return fail(text);
  }
  return actions;
}

std::vector<std::string> check_feasibility(const Environment& env, const WorldState& state,
                                           const std::map<std::string, Skill>& actions) {
  std::vector<std::string> reasons;
  std::map<std::string, std::string> mover;   // object -> robot moving it
  std::map<std::string, std::string> placer;  // place (an object, or an area's spot) -> robot
  // A spot target is the spot of that name in the placing arm's own area: in a world whose areas
  // share spot names (Environment C), two arms placing on "middle" of two areas do not conflict.
  const auto place_key = [&env](const std::string& robot, const std::string& target) {
    const ArmSpec* arm = env.find_arm(robot);
    if (arm == nullptr || env.find_object(target) != nullptr) return target;
    return arm->area + "\n" + target;
  };
  // The arms whose skill may start, with the end-effector positions of its grasp and place.
  std::vector<std::pair<const ArmSpec*, ArmWaypoints>> goal_poses;
  for (const auto& [robot, skill] : actions) {
    if (skill.is_idle()) continue;
    if (auto ok = check_skill_preconditions(env, state, robot, skill); !ok) {
      reasons.push_back(robot + ": " + ok.error().message);
    } else if (const ArmSpec* arm = env.find_arm(robot);
               arm && skill.kind == SkillKind::pick_and_place) {
      goal_poses.emplace_back(arm, arm_waypoints(env, state, *arm, skill));
    }
    if (auto it = mover.find(skill.object); it != mover.end()) {
      reasons.push_back(robot + " and " + it->second + " both move " + skill.object +
                        " in the same round");
    }
    mover.emplace(skill.object, robot);
    if (skill.kind == SkillKind::pick_and_place) {
      const std::string place = place_key(robot, skill.target);
      if (auto it = placer.find(place); it != placer.end()) {
        reasons.push_back(robot + " and " + it->second + " both place on " + skill.target +
                          " in the same round");
      }
      placer.emplace(place, robot);
    }
  }
  for (const auto& [robot, skill] : actions) {
    if (skill.kind != SkillKind::pick_and_place) continue;
    if (auto it = mover.find(skill.target); it != mover.end() && it->second != robot) {
      reasons.push_back(robot + " places on " + skill.target + ", which " + it->second +
                        " moves in the same round");
    }
  }
  // The original checks the arms' goal poses of each step of the plan together (all grasp, then
  // all place) for collisions before executing; lipbench's arms are their end effectors, and two
  // busy arms of one area collide closer than the safety distance (harness/simulator.h).
  const double safety = env.physics.safety_distance;
  auto at = [](const Eigen::Vector3d& p) {
    return fmt::format("({:.2f}, {:.2f}, {:.2f})", p.x(), p.y(), p.z());
  };
  for (std::size_t i = 0; i < goal_poses.size(); ++i) {
    for (std::size_t j = i + 1; j < goal_poses.size(); ++j) {
      const auto& [a, pa] = goal_poses[i];
      const auto& [b, pb] = goal_poses[j];
      if (a->area != b->area) continue;
      for (const auto& [goal, p, q] :
           {std::tuple{"grasp", pa.grasp, pb.grasp}, std::tuple{"place", pa.place, pb.place}}) {
        if ((p - q).norm() >= safety) continue;
        reasons.push_back(fmt::format(
            "Goal poses collide when both {}: {} at {} and {} at {} are closer than {:.2f} m", goal,
            a->name, at(p), b->name, at(q), safety));
      }
    }
  }
  return reasons;
}

}  // namespace lipbench::roco
