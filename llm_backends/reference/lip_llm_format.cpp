// The reference model's answers to LiP-LLM's prompts (planners/lip_llm/prompts/): the next skill
// of its plan for the skill-list format, and chain-of-thought dependencies for the graph format.

#include <algorithm>
#include <cctype>
#include <random>

#include "llm_backends/reference/error_channels.h"
#include "llm_backends/reference/formats.h"

namespace lipbench::llm::reference {

namespace {

/// The rest of a skill list after the listed skills as the model writes it: the transfer channel
/// acts on the whole list (the listed skills, then `rest`, from the prompt's `world`), so a
/// transfer slips alike however far the list has come. `rest` unchanged when the slip would
/// change skills already listed.
std::vector<PlanSkill> rest_as_planned(const ReferenceContext& context, const TextWorld& world,
                                       const std::vector<std::string>& listed,
                                       std::vector<PlanSkill> rest,
                                       const std::string& instruction) {
  if (context.noise().transfer_slip <= 0) return rest;
  std::vector<PlanSkill> whole;
  for (const auto& text : listed) {
    if (auto skill = parse_plan_skill(text)) whole.push_back(*skill);
  }
  const auto written = static_cast<std::ptrdiff_t>(whole.size());
  whole.insert(whole.end(), rest.begin(), rest.end());
  std::vector<PlanSkill> planned = context.as_planned(whole, world, instruction);
  if (static_cast<std::ptrdiff_t>(planned.size()) < written ||
      !std::equal(whole.begin(), whole.begin() + written, planned.begin()))
    return rest;
  return {planned.begin() + written, planned.end()};
}

/// The skill the model puts after the listed ones: the next of its plan, or "done()" when the
/// plan is complete. When the list left its plan, it replans from the state the list leads to.
/// Empty when the model does not understand the prompt or the instruction (it has no preferred
/// candidate: see candidate_logprob).
std::string next_skill(const ReferenceContext& context, const std::string& prompt) {
  auto world = context.remembered_world(context.scene_of(prompt));
  if (!world) return "";
  const std::string instruction = instruction_of(prompt);
  const std::vector<std::string> chosen = listed_skills(prompt);
  auto plan = context.plan_for(*world, instruction);
  if (!plan) return "";
  bool follows = chosen.size() <= plan->size();
  for (std::size_t i = 0; follows && i < chosen.size(); ++i)
    follows = (*plan)[i].text() == chosen[i];
  if (follows) return chosen.size() == plan->size() ? "done()" : (*plan)[chosen.size()].text();
  TextWorld advanced = *world;
  for (const auto& text : chosen) {
    if (auto skill = parse_plan_skill(text)) apply_skill(advanced, *skill);
  }
  auto goal = context.goal_for(*world, instruction);
  if (!goal) return "done()";
  auto rest = derive_skill_list(advanced, resolve_goal(*world, *goal));
  if (!rest || rest->empty()) return "done()";
  *rest = rest_as_planned(context, *world, chosen, std::move(*rest), instruction);
  if (rest->empty()) return "done()";
  return rest->front().text();
}

std::string dependency_answer(const ReferenceContext& context, const std::string& prompt,
                              int sample) {
  auto world = context.remembered_world(context.scene_of(prompt));
  std::vector<PlanSkill> skills;
  for (const auto& text : listed_skills(prompt)) {
    if (auto s = parse_plan_skill(text)) skills.push_back(*s);
  }
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  if (world) edges = derive_dependencies(*world, skills);
  const auto& noise = context.noise();
  // A transfer the model misplans, it misplans in its graph as in its list: one draw per
  // transfer of the instruction (drop_transfer_edges).
  if (noise.transfer_slip > 0 && world) {
    edges = drop_transfer_edges(std::move(edges), skills, find_transfers(*world, skills),
                                noise.transfer_slip, context.transfer_seed(instruction_of(prompt)));
  }
  if ((noise.edge_drop > 0 || noise.edge_spurious > 0) && !skills.empty()) {
    std::mt19937_64 rng = context.rng(prompt, 0xED6Eull + static_cast<std::uint64_t>(sample));
    edges =
        corrupt_edges(std::move(edges), skills.size(), noise.edge_drop, noise.edge_spurious, rng);
  }
  std::string text = "Reasoning:";
  if (edges.empty()) text += " No skill has to wait for another; all can run in parallel.";
  for (const auto& [from, to] : edges) {
    text += " Skill " + std::to_string(to + 1) + " (" + skills[to].text() +
            ") can start only after skill " + std::to_string(from + 1) + " (" +
            skills[from].text() + ").";
  }
  text += "\nDependencies:\n";
  if (edges.empty()) text += "none\n";
  for (const auto& [from, to] : edges)
    text += std::to_string(from + 1) + " -> " + std::to_string(to + 1) + "\n";
  return text;
}

/// The rest of the skill list after the listed skills, numbered on from them and ending with
/// done(); when the prompt ends with an open numbered line ("3. "), the first skill continues it.
/// What the model did not understand, said, when it has no plan.
std::string skill_list_answer(const ReferenceContext& context, const std::string& prompt) {
  auto world = context.remembered_world(context.scene_of(prompt));
  if (!world) return "I cannot read the environment.";
  const std::string instruction = instruction_of(prompt);
  std::vector<std::string> listed = listed_skills(prompt);
  auto goal = context.goal_for(*world, instruction);
  if (!goal) return goal.error().message;
  TextWorld advanced = *world;
  for (const auto& text : listed) {
    if (auto skill = parse_plan_skill(text)) apply_skill(advanced, *skill);
  }
  auto rest = derive_skill_list(advanced, resolve_goal(*world, *goal));
  if (!rest) return "I find no plan for '" + instruction + "'";
  *rest = rest_as_planned(context, *world, listed, std::move(*rest), instruction);
  std::vector<std::string> texts;
  for (const auto& s : *rest) texts.push_back(s.text());
  texts.push_back("done()");
  const auto last_line = prompt.substr(prompt.rfind('\n') + 1);
  const bool open_line = !last_line.empty() &&
                         std::isdigit(static_cast<unsigned char>(last_line[0])) &&
                         last_line.find_first_not_of("0123456789. )") == std::string::npos;
  std::string text;
  std::size_t number = listed.size() + 1;
  for (std::size_t i = 0; i < texts.size(); ++i, ++number) {
    if (i > 0) text += "\n";
    if (i > 0 || !open_line) text += std::to_string(number) + ". ";
    text += texts[i];
  }
  return text + "\n";
}

}  // namespace

std::vector<PromptFormat> lip_llm_formats() {
  return {
      {"### LiP-LLM skill list generation",
       [](const ReferenceContext& c, const std::string& p, int) {
         std::string skill = next_skill(c, p);
         if (!skill.empty()) return skill;
         auto world = c.remembered_world(c.scene_of(p));
         if (!world) return std::string("I cannot read the environment.");
         return c.no_plan_reason(*world, instruction_of(p));
       },
       [](const ReferenceContext& c, const std::string& p) { return next_skill(c, p); },
       AnswerForm::skill_list},
      {"### LiP-LLM dependency graph generation",
       [](const ReferenceContext& c, const std::string& p, int sample) {
         return dependency_answer(c, p, sample);
       },
       nullptr, AnswerForm::dependencies},
      // The same forms for prompts of other wording, read by content.
      {"",
       [](const ReferenceContext& c, const std::string& p, int) { return skill_list_answer(c, p); },
       [](const ReferenceContext& c, const std::string& p) { return next_skill(c, p); },
       AnswerForm::skill_list},
      {"",
       [](const ReferenceContext& c, const std::string& p, int sample) {
         return dependency_answer(c, p, sample);
       },
       nullptr, AnswerForm::dependencies},
  };
}

}  // namespace lipbench::llm::reference
