// The reference model's answers to the SMART-LLM-style planner's three prompts
// (planners/smart_llm/prompts/): its skill list grouped into subtasks in prose, the robots able
// to execute each skill, and the rounds of its schedule written in the plan language. Names in
// the plan are corrupted by the name-noise channel; the constraint-noise channel makes the model
// ignore the robots' colour constraints (one decision per environment and instruction, shared by
// the coalition and allocation prompts).

#include <algorithm>
#include <cctype>
#include <map>
#include <numeric>
#include <optional>
#include <regex>
#include <sstream>

#include "llm_backends/reference/error_channels.h"
#include "llm_backends/reference/formats.h"
#include "llm_backends/reference/joint_plan.h"
#include "util/regex.h"
#include "util/strings.h"

namespace lipbench::llm::reference {

namespace {

constexpr std::uint64_t kConstraintSalt = 0x5A4C0457ull;
constexpr std::uint64_t kNameSalt = 0x5A4A11ull;
constexpr std::uint64_t kStepSlipSalt = 0x5A5119ull;
constexpr std::uint64_t kMisallocationSalt = 0x5AA110Cull;

/// A subtask of a decomposition: its description and its skills in order.
struct Subtask {
  std::string description;
  std::vector<PlanSkill> skills;
};

/// The text after the last line equal to `header`, up to the first later line equal to `until`
/// (or the end); empty when the header is absent.
std::string block_after(const std::string& prompt, const std::string& header,
                        const std::string& until) {
  auto at = prompt.rfind("\n" + header + "\n");
  if (at == std::string::npos) return "";
  at += header.size() + 2;
  auto end = until.empty() ? std::string::npos : prompt.find("\n" + until + "\n", at - 1);
  return prompt.substr(at, end == std::string::npos ? std::string::npos : end + 1 - at);
}

/// The skills named in free text, in order of appearance.
std::vector<PlanSkill> skills_in(const std::string& text) {
  static const Regex skill(R"((pick_and_place|transport)\([^()\n]*\))");
  std::vector<PlanSkill> skills;
  for (RegexIterator it(text.begin(), text.end(), skill), end; it != end; ++it) {
    if (auto parsed = parse_plan_skill(it->str())) skills.push_back(*parsed);
  }
  return skills;
}

/// Reads "# SubTask k: ..." headers and "Skills: ..." lines; skills before any header form a
/// subtask of their own.
std::vector<Subtask> read_decomposition(const std::string& text) {
  std::vector<Subtask> subtasks;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("# SubTask ", 0) == 0) {
      const auto colon = line.find(':');
      std::string description = colon == std::string::npos ? "" : line.substr(colon + 1);
      description.erase(0, description.find_first_not_of(' '));
      subtasks.push_back({description, {}});
      continue;
    }
    if (line.rfind("Skills:", 0) != 0) continue;
    auto skills = skills_in(line);
    if (skills.empty()) continue;
    if (subtasks.empty()) subtasks.push_back({"", {}});
    subtasks.back().skills.insert(subtasks.back().skills.end(), skills.begin(), skills.end());
  }
  return subtasks;
}

std::vector<PlanSkill> flatten(const std::vector<Subtask>& subtasks) {
  std::vector<PlanSkill> skills;
  for (const auto& s : subtasks) skills.insert(skills.end(), s.skills.begin(), s.skills.end());
  return skills;
}

/// "put the red block on the middle", "stack the red block on the blue block", ...
std::string phrase(const TextWorld& world, const PlanSkill& skill) {
  if (skill.transport) return "bring the " + skill.object + " to the " + skill.target;
  if (world.object(skill.target)) {
    const bool bowl =
        skill.target.size() > 5 && skill.target.substr(skill.target.size() - 5) == " bowl";
    return (bowl ? "put the " + skill.object + " in the "
                 : "stack the " + skill.object + " on the ") +
           skill.target;
  }
  return "put the " + skill.object + " on the " + skill.target;
}

/// The plan grouped into subtasks: skills joined by dependency edges belong together; subtasks
/// in the order of their first skill, skills in plan order.
std::vector<Subtask> group_subtasks(const TextWorld& world, const std::vector<PlanSkill>& plan) {
  std::vector<std::size_t> parent(plan.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](std::size_t k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  for (const auto& [from, to] : derive_dependencies(world, plan)) parent[root(to)] = root(from);
  std::vector<Subtask> subtasks;
  std::map<std::size_t, std::size_t> index;  // component root -> subtask
  TextWorld advanced = world;
  for (std::size_t k = 0; k < plan.size(); ++k) {
    auto [it, fresh] = index.emplace(root(k), subtasks.size());
    if (fresh) subtasks.emplace_back();
    Subtask& subtask = subtasks[it->second];
    std::string text = phrase(advanced, plan[k]);
    subtask.description += subtask.skills.empty() ? text : ", then " + text;
    subtask.skills.push_back(plan[k]);
    apply_skill(advanced, plan[k]);
  }
  for (auto& s : subtasks) {
    s.description[0] =
        static_cast<char>(std::toupper(static_cast<unsigned char>(s.description[0])));
    s.description += ".";
  }
  return subtasks;
}

std::string decomposition_answer(const ReferenceContext& context, const std::string& prompt) {
  auto world = context.remembered_world(context.scene_of(prompt));
  if (!world) return "# SubTask 1: I cannot read the environment.\nSkills: none\n";
  auto plan = context.plan_for(*world, instruction_of(prompt));
  if (!plan)
    return "# SubTask 1: I do not know how to accomplish this instruction.\nSkills: none\n";
  if (plan->empty())
    return "# SubTask 1: Nothing to do; the instruction is already accomplished.\nSkills: none\n";
  std::string text;
  // The written decomposition may slip steps (the free-text-plan channel).
  std::vector<PlanSkill> steps = *plan;
  if (context.noise().step_slip > 0) {
    std::mt19937_64 rng = context.rng(prompt, kStepSlipSalt);
    steps = slip_steps(std::move(steps), context.noise().step_slip, rng);
  }
  auto subtasks = group_subtasks(*world, steps);
  for (std::size_t i = 0; i < subtasks.size(); ++i) {
    std::vector<std::string> skills;
    for (const auto& s : subtasks[i].skills) skills.push_back(s.text());
    text += "# SubTask " + std::to_string(i + 1) + ": " + subtasks[i].description + "\n";
    text += "Skills: " + join(skills, "; ") + "\n";
  }
  return text;
}

/// can_execute, and a transport of an object on a robot's tray only by that robot.
bool able(const TextWorld& world, const std::string& robot, const Capability& capability,
          const PlanSkill& skill) {
  if (!can_execute(world, robot, capability, skill)) return false;
  const TextObject* object = world.object(skill.object);
  return !skill.transport || object->location.kind != TextLocation::Kind::robot ||
         object->location.name == robot;
}

/// Whether the model ignores colour constraints for this environment and instruction.
bool ignores_constraints(const ReferenceContext& context, const std::string& observation,
                         const std::string& instruction) {
  // A draw in [0, 1) is never below a rate of 0: the noiseless model draws nothing.
  return context.noise().constraint_noise > 0 &&
         context.draw(observation + "\n" + instruction, kConstraintSalt) <
             context.noise().constraint_noise;
}

std::vector<std::string> robot_order(const TextWorld& world) {
  std::vector<std::string> order;
  for (const auto& r : world.robots) order.push_back(r.name);
  return order;
}

std::string coalition_answer(const ReferenceContext& context, const std::string& prompt) {
  const std::string observation = context.scene_of(prompt);
  auto world = context.remembered_world(observation);
  if (!world) return "I cannot read the environment.\n";
  const auto subtasks = read_decomposition(block_after(prompt, "Decomposition:", "Coalition:"));
  if (flatten(subtasks).empty()) return "There is no skill to allocate.\n";
  const auto capabilities =
      capabilities_from(*world, ignores_constraints(context, observation, instruction_of(prompt)));
  TextWorld advanced = *world;
  std::string text;
  for (std::size_t i = 0; i < subtasks.size(); ++i) {
    text += "# SubTask " + std::to_string(i + 1) + ": " + subtasks[i].description + "\n";
    std::vector<std::string> team;
    for (const auto& skill : subtasks[i].skills) {
      std::vector<std::string> capable;
      for (const auto& robot : robot_order(*world)) {
        auto c = capabilities.find(robot);
        if (c != capabilities.end() && able(advanced, robot, c->second, skill))
          capable.push_back(robot);
      }
      text +=
          "- " + skill.text() + ": " + (capable.empty() ? "no robot" : join(capable, ", ")) + "\n";
      for (const auto& r : capable) {
        if (std::find(team.begin(), team.end(), r) == team.end()) team.push_back(r);
      }
      apply_skill(advanced, skill);
    }
    text += "Team: " + (team.empty() ? "no robot" : join(team, ", ")) + "\n";
  }
  return text;
}

/// Where the model pictures a spot across its area, from its name: -1 for "left", +1 for
/// "right", 0 for the middle column; std::nullopt when the name does not say.
std::optional<int> spot_column(const std::string& spot) {
  const bool left = spot.find("left") != std::string::npos;
  const bool right = spot.find("right") != std::string::npos;
  if (left != right) return left ? -1 : 1;
  if (left) return std::nullopt;
  for (const char* centre : {"middle", "top side", "bottom side", "centre", "center"}) {
    if (spot.find(centre) != std::string::npos) return 0;
  }
  return std::nullopt;
}

/// The column of the spot at the bottom of the stack of `name` (an object) or of `name` itself
/// (a spot); std::nullopt when unknown or on a robot.
std::optional<int> column_of(const TextWorld& world, std::string name) {
  for (int depth = 0; depth < 16; ++depth) {
    const TextObject* object = world.object(name);
    if (!object) return spot_column(name);
    if (object->location.kind == TextLocation::Kind::robot) return std::nullopt;
    if (object->location.kind == TextLocation::Kind::spot)
      return spot_column(object->location.name);
    name = object->location.name;
  }
  return std::nullopt;
}

/// The columns an arm's skill touches (where it grasps and where it places).
std::optional<std::pair<int, int>> skill_columns(const TextWorld& world, const PlanSkill& skill) {
  auto from = column_of(world, skill.object);
  auto to = column_of(world, skill.target);
  if (!from || !to) return std::nullopt;
  return std::pair{std::min(*from, *to), std::max(*from, *to)};
}

/// True when two arms could get in each other's way doing these skills at the same time: both
/// work on one area and the left arm's work does not stay left of the right arm's work.
bool arms_interfere(const TextWorld& world, const TextRobot& a, const PlanSkill& skill_a,
                    const TextRobot& b, const PlanSkill& skill_b) {
  if (!a.arm || !b.arm || a.area != b.area) return false;
  if (a.base_x == b.base_x) return true;
  auto ca = skill_columns(world, skill_a);
  auto cb = skill_columns(world, skill_b);
  if (!ca || !cb) return true;
  return a.base_x < b.base_x ? ca->second >= cb->first : cb->second >= ca->first;
}

/// A robot and the skill it is given (or was scheduled for).
using Assignment = std::pair<std::string, PlanSkill>;

/// Gives the skills from `next` on to robots so that no two arms interfere, each trying its
/// scheduled robot first and then the others in `order`; false when there is no such assignment.
bool separate(const TextWorld& world, const std::vector<Assignment>& skills,
              const std::map<std::string, Capability>& capabilities,
              const std::vector<std::string>& order, std::map<std::string, PlanSkill>& chosen,
              std::size_t next) {
  if (next == skills.size()) return true;
  std::vector<std::string> candidates{skills[next].first};
  for (const auto& robot : order) {
    if (robot != skills[next].first) candidates.push_back(robot);
  }
  const PlanSkill& skill = skills[next].second;
  for (const auto& robot : candidates) {
    if (chosen.count(robot)) continue;
    auto cap = capabilities.find(robot);
    const TextRobot* me = world.robot(robot);
    if (!me || cap == capabilities.end() || !able(world, robot, cap->second, skill)) continue;
    bool clash = false;
    for (const auto& [other, other_skill] : chosen) {
      const TextRobot* them = world.robot(other);
      clash = clash || !them || arms_interfere(world, *me, skill, *them, other_skill);
    }
    if (clash) continue;
    chosen[robot] = skill;
    if (separate(world, skills, capabilities, order, chosen, next + 1)) return true;
    chosen.erase(robot);
  }
  return false;
}

/// Reassigns the skills of each scheduled round so that arms working side by side do not cross,
/// where such an assignment exists; otherwise the round stays as scheduled. Rounds are never
/// split: the original runs the allocated robots' code in parallel threads and does not reason
/// about arms crossing (docs/planners.md, "SMART-LLM: differences from the original").
std::vector<std::map<std::string, PlanSkill>> avoid_crossing(
    const TextWorld& initial, const std::vector<std::map<std::string, PlanSkill>>& scheduled,
    const std::map<std::string, Capability>& capabilities, const std::vector<std::string>& order) {
  TextWorld world = initial;
  std::vector<std::map<std::string, PlanSkill>> rounds;
  for (const auto& round : scheduled) {
    std::vector<Assignment> skills;
    for (const auto& robot : order) {
      if (auto it = round.find(robot); it != round.end()) skills.emplace_back(robot, it->second);
    }
    std::map<std::string, PlanSkill> chosen;
    if (!separate(world, skills, capabilities, order, chosen, 0)) chosen = round;
    for (const auto& [robot, skill] : chosen) apply_skill(world, skill);
    rounds.push_back(std::move(chosen));
  }
  return rounds;
}

std::string allocation_answer(const ReferenceContext& context, const std::string& prompt) {
  const std::string observation = context.scene_of(prompt);
  const std::string instruction = instruction_of(prompt);
  auto world = context.remembered_world(observation);
  if (!world) return "I cannot read the environment.\n";
  std::vector<PlanSkill> skills =
      flatten(read_decomposition(block_after(prompt, "Decomposition:", "Coalition:")));
  if (prompt.find("\nDecomposition:\n") == std::string::npos) {
    if (auto plan = context.plan_for(*world, instruction)) skills = *plan;
  }
  const auto capabilities =
      capabilities_from(*world, ignores_constraints(context, observation, instruction));
  const auto order = robot_order(*world);
  auto [scheduled, left] =
      schedule_rounds(*world, skills, derive_dependencies(*world, skills), capabilities, order);
  auto rounds = avoid_crossing(*world, scheduled, capabilities, order);
  // Each allocated skill may be given to the wrong robot of the scene (free-text allocation).
  if (context.noise().misallocation > 0) {
    std::mt19937_64 rng = context.rng(prompt, kMisallocationSalt);
    for (auto& round : rounds)
      round = misallocate_round(std::move(round), order, context.noise().misallocation, rng);
  }
  const std::size_t placed = skills.size() - left.size();
  std::string text = "# " + std::to_string(placed) + (placed == 1 ? " skill in " : " skills in ") +
                     std::to_string(rounds.size()) +
                     (rounds.size() == 1 ? " step.\n" : " steps.\n");
  for (const auto& skill : left)
    text += "# No robot of the coalitions can execute " + skill.text() + ".\n";
  text += "plan:\n";
  for (const auto& round : rounds) {
    text += "  parallel:\n";
    for (const auto& robot : order) {
      if (auto it = round.find(robot); it != round.end())
        text += "    " + robot + ": " + it->second.text() + "\n";
    }
  }
  text += "end\n";
  return context.corrupt_names(text, instruction, kNameSalt);
}

}  // namespace

std::vector<PromptFormat> smart_llm_formats() {
  auto decomposition = [](const ReferenceContext& c, const std::string& p, int) {
    return decomposition_answer(c, p);
  };
  auto coalition = [](const ReferenceContext& c, const std::string& p, int) {
    return coalition_answer(c, p);
  };
  auto allocation = [](const ReferenceContext& c, const std::string& p, int) {
    return allocation_answer(c, p);
  };
  return {
      {"### SMART-LLM task decomposition", decomposition, nullptr, AnswerForm::smart_decomposition},
      {"### SMART-LLM coalition formation", coalition, nullptr, AnswerForm::smart_coalition},
      {"### SMART-LLM task allocation", allocation, nullptr, AnswerForm::smart_plan},
      // The same forms for prompts of other wording, read by content.
      {"", decomposition, nullptr, AnswerForm::smart_decomposition},
      {"", coalition, nullptr, AnswerForm::smart_coalition},
      {"", allocation, nullptr, AnswerForm::smart_plan},
  };
}

}  // namespace lipbench::llm::reference
