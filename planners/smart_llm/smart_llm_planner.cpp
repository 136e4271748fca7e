#include "planners/smart_llm/smart_llm_planner.h"

#include <fmt/format.h>

#include <cctype>
#include <optional>
#include <stdexcept>
#include <variant>

#include "llm/prompt_forms.h"
#include "planners/smart_llm/plan_language.h"
#include "planners/smart_llm/prompts.h"

namespace lipbench {

namespace {

std::string without_trailing_space(std::string text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  return text;
}

nlohmann::json step_to_json(const std::map<std::string, Skill>& step) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [robot, skill] : step) out[robot] = to_string(skill);
  return out;
}

class SmartLlmPlanner : public Planner {
 public:
  explicit SmartLlmPlanner(const PlannerParams& params)
      : max_tokens_(static_cast<int>(param_int(params, "max_tokens"))),
        temperature_(param_double(params, "temperature")) {
    if (max_tokens_ < 1) throw std::invalid_argument("smart-llm: max_tokens must be >= 1");
    if (!(temperature_ >= 0)) throw std::invalid_argument("smart-llm: temperature must be >= 0");
  }

  StepProposal propose(PlannerContext& context, const PlannerView& view) override {
    if (!plan_) {
      if (auto failure = make_plan(context, view)) return *failure;
    }
    if (next_ >= plan_->steps.size()) return StepProposal::finished();
    // Groups are barriers: in async mode the next one waits until every robot is idle.
    if (view.idle_robots.size() < context.env.robot_names().size()) return StepProposal::act({});
    const std::size_t group = next_++;
    context.trace.push_back({{"event", "step"},
                             {"step", view.step},
                             {"group", group + 1},
                             {"skills", step_to_json(plan_->steps[group])}});
    return StepProposal::act(plan_->steps[group]);
  }

  void observe(PlannerContext& context, const std::vector<TimelineEntry>& outcomes) override {
    // Open loop: outcomes are recorded, the plan is never revised.
    for (const auto& outcome : outcomes) {
      if (outcome.succeeded) continue;
      context.trace.push_back({{"event", "skill_failed"},
                               {"robot", outcome.robot},
                               {"skill", outcome.skill},
                               {"reason", outcome.reason}});
    }
  }

 private:
  /// One generate call of a stage; the answer, or the failure that ends the trial.
  std::variant<std::string, StepProposal> ask(PlannerContext& context, const std::string& stage,
                                              const std::string& prompt) {
    llm::GenerateRequest request;
    request.prompt = prompt;
    llm::fill_both_forms(request);  // chat-only models get it as system + user messages
    request.max_tokens = max_tokens_;
    request.temperature = temperature_;
    auto answer = context.model.generate(request);
    if (!answer) {
      return StepProposal::failed("llm",
                                  stage + ": LLM generation failed: " + answer.error().message);
    }
    std::string text = answer->texts.at(0);
    context.trace.push_back({{"event", stage},
                             {"prompt_chars", prompt.size()},
                             {"tokens_in", answer->stats.tokens_in},
                             {"tokens_out", answer->stats.tokens_out},
                             {"answer", text}});
    return text;
  }

  /// The three stages and the parse; std::nullopt when a plan was made.
  std::optional<StepProposal> make_plan(PlannerContext& context, const PlannerView& view) {
    std::string robots;
    for (const auto& name : context.env.robot_names())
      robots += (robots.empty() ? "" : ", ") + name;
    std::vector<std::pair<std::string, std::string>> values{{"robots", robots},
                                                            {"observation", view.observation},
                                                            {"instruction", context.instruction}};
    auto decomposition = ask(context, "decomposition",
                             smart_llm::fill_prompt(smart_llm::decomposition_template(), values));
    if (auto* failed = std::get_if<StepProposal>(&decomposition)) return *failed;
    values.emplace_back("decomposition",
                        without_trailing_space(std::get<std::string>(decomposition)));
    auto coalition =
        ask(context, "coalition", smart_llm::fill_prompt(smart_llm::coalition_template(), values));
    if (auto* failed = std::get_if<StepProposal>(&coalition)) return *failed;
    values.emplace_back("coalition", without_trailing_space(std::get<std::string>(coalition)));
    auto allocation = ask(context, "allocation",
                          smart_llm::fill_prompt(smart_llm::allocation_template(), values));
    if (auto* failed = std::get_if<StepProposal>(&allocation)) return *failed;
    auto parsed = smart_llm::parse_plan_language(std::get<std::string>(allocation), context.env);
    if (!parsed) {
      context.trace.push_back({{"event", "plan_rejected"}, {"error", parsed.error().message}});
      return StepProposal::failed("parse", parsed.error().message);
    }
    nlohmann::json steps = nlohmann::json::array();
    for (const auto& step : parsed->steps) steps.push_back(step_to_json(step));
    context.trace.push_back({{"event", "plan"}, {"steps", steps}});
    plan_ = std::move(*parsed);
    return std::nullopt;
  }

  int max_tokens_;
  double temperature_;
  std::optional<Plan> plan_;
  std::size_t next_ = 0;  ///< the plan group the next proposal executes
};

}  // namespace

void register_smart_llm_planner(PlannerRegistry& registry) {
  registry.add(
      {"smart-llm",
       "SMART-LLM-style single shot: decomposition, coalitions, allocated plan, open loop",
       {{"max_tokens", "1024", "tokens per LLM call (each of the three stages)"},
        {"temperature", "0", "sampling temperature of the three calls"}}},
      [](const PlannerParams& params) { return std::make_unique<SmartLlmPlanner>(params); });
}

}  // namespace lipbench
