#include "planners/lip_llm/skill_list.h"

#include <fmt/format.h>

#include <stdexcept>

#include "planners/lip_llm/prompts.h"

namespace lipbench::lip_llm {

namespace {

Unexpected<SkillListFailure> failure(std::string kind, std::string message) {
  return {SkillListFailure{std::move(kind), std::move(message)}};
}

/// Scores every candidate; log-probabilities in candidate order or the failed request's message.
Result<std::vector<double>> score(llm::LanguageModel& model, bool batched,
                                  const std::string& prompt,
                                  const std::vector<std::string>& candidates) {
  if (batched) {
    auto r = model.score({prompt, candidates});
    if (!r) return fail("LLM scoring failed: " + r.error().message);
    return r->logprobs;
  }
  std::vector<double> scores;
  for (const auto& c : candidates) {
    auto r = model.score({prompt, {c}});
    if (!r) return fail("LLM scoring failed: " + r.error().message);
    scores.push_back(r->logprobs.at(0));
  }
  return scores;
}

}  // namespace

bool parse_scoring_mode(const std::string& planner, const std::string& mode) {
  if (mode == "batched") return true;
  if (mode == "per-candidate") return false;
  throw std::invalid_argument(planner + ": scoring must be batched or per-candidate, got '" + mode +
                              "'");
}

Result<std::vector<Skill>, SkillListFailure> generate_skill_list(PlannerContext& context,
                                                                 const std::string& observation,
                                                                 const SkillListOptions& options) {
  std::vector<std::string> candidates;
  for (const auto& s : context.skill_set) candidates.push_back(to_string(s));
  const std::string robot_count =
      std::to_string(context.env.arms.size() + context.env.mobiles.size());
  std::vector<Skill> chosen;
  nlohmann::json scores_trace = nlohmann::json::array();
  while (true) {
    if (static_cast<int>(chosen.size()) >= options.max_skills) {
      return failure("planner", fmt::format("skill list reached {} skills without done()",
                                            options.max_skills));
    }
    std::string prompt =
        fill_template(skill_list_template(), {{"robot_count", robot_count},
                                              {"observation", observation},
                                              {"instruction", context.instruction},
                                              {"skills", numbered_skills(chosen, true)}});
    auto scores = score(context.model, options.batched, prompt, candidates);
    if (!scores) return failure("llm", scores.error().message);
    std::size_t best = 0;
    for (std::size_t i = 1; i < scores->size(); ++i) {
      if ((*scores)[i] > (*scores)[best]) best = i;
    }
    const Skill& skill = context.skill_set[best];
    scores_trace.push_back({{"skill", candidates[best]}, {"logprob", (*scores)[best]}});
    if (skill.kind == SkillKind::done) break;
    chosen.push_back(skill);
  }
  nlohmann::json list = nlohmann::json::array();
  for (const auto& s : chosen) list.push_back(to_string(s));
  context.trace.push_back({{"event", "skill_list"}, {"skills", list}, {"choices", scores_trace}});
  return chosen;
}

}  // namespace lipbench::lip_llm
