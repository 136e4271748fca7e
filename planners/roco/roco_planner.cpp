#include "planners/roco/roco_planner.h"

#include <fmt/format.h>

#include <regex>
#include <sstream>

#include "planners/roco/roco_parser.h"
#include "util/strings.h"

namespace lipbench {

std::string private_view(const std::string& observation, const std::string& robot) {
  std::istringstream lines(observation);
  std::string line, out;
  enum class Section { other, robots, objects } section = Section::other;
  static const std::regex access(R"(Reachable by ([^;]+); graspable by ([^.]+)\.)");
  while (std::getline(lines, line)) {
    if (line == "Robots:") section = Section::robots;
    else if (line == "Objects:") section = Section::objects;
    else if (line.rfind("- ", 0) != 0) section = Section::other;
    // Other arms (and their colour constraints) are private to them; mobile robots are in view.
    if (section == Section::robots && line.rfind("- ", 0) == 0 && line.rfind("- " + robot + ":", 0) != 0 &&
        line.find(": mobile robot at") == std::string::npos) {
      continue;
    }
    if (section == Section::objects) {
      std::smatch m;
      if (std::regex_search(line, m, access)) {
        auto has = [&](const std::string& list) {
          return std::regex_search(list, std::regex("\\b" + robot + "\\b"));
        };
        std::string mine = !has(m[1]) ? "You cannot reach it."
                           : has(m[2]) ? "You can reach and grasp it."
                                       : "You can reach it but may not grasp it.";
        line = m.prefix().str() + mine + m.suffix().str();
      } else if (line.find("No arm can reach it") != std::string::npos) {
        line = line.substr(0, line.find("No arm can reach it")) + "You cannot reach it.";
      }
    }
    out += line + "\n";
  }
  return out;
}

namespace {

class RocoPlanner : public Planner {
 public:
  explicit RocoPlanner(const PlannerParams& params)
      : max_calls_(static_cast<int>(param_int(params, "max_calls"))),
        max_replans_(static_cast<int>(param_int(params, "max_replans"))),
        max_tokens_(static_cast<int>(param_int(params, "max_tokens"))),
        temperature_(param_double(params, "temperature")) {
    if (max_calls_ < 1) throw std::invalid_argument("roco: max_calls must be >= 1");
    if (max_replans_ < 0) throw std::invalid_argument("roco: max_replans must be >= 0");
    if (max_tokens_ < 1) throw std::invalid_argument("roco: max_tokens must be >= 1");
  }

  StepProposal propose(PlannerContext& context, const PlannerView& view) override {
    const std::vector<std::string> robots = context.env.robot_names();
    std::string feedback;
    std::string last_reason = "no plan";
    for (int attempt = 0; attempt <= max_replans_; ++attempt) {
      std::vector<std::pair<std::string, std::string>> dialogue;
      std::string plan_reply;
      nlohmann::json calls = nlohmann::json::array();
      for (int call = 0; call < max_calls_; ++call) {
        const std::string& agent = robots[static_cast<std::size_t>(call) % robots.size()];
        const bool must_execute = call == max_calls_ - 1;
        llm::GenerateRequest request;
        request.messages = {{"system", system_prompt(context, view, agent, robots)},
                            {"user", user_prompt(context, feedback, dialogue, agent, must_execute)}};
        request.max_tokens = max_tokens_;
        request.temperature = temperature_;
        request.sample_index = attempt;
        auto answer = context.model.generate(request);
        if (!answer) return StepProposal::failed("llm", "LLM generation failed: " + answer.error().message);
        const std::string& reply = answer->texts.at(0);
        std::int64_t prompt_chars = 0;
        for (const auto& m : request.messages) prompt_chars += static_cast<std::int64_t>(m.content.size());
        calls.push_back({{"agent", agent}, {"prompt_chars", prompt_chars},
                         {"tokens_in", answer->stats.tokens_in}, {"reply", reply}});
        dialogue.emplace_back(agent, reply);
        if (roco::declares_done(reply)) {
          context.trace.push_back({{"event", "dialogue"}, {"step", view.step}, {"attempt", attempt},
                                   {"calls", calls}, {"outcome", "done"}});
          return StepProposal::finished();
        }
        const bool everyone_spoke = call + 1 >= static_cast<int>(robots.size());
        if (reply.find("EXECUTE") != std::string::npos && (everyone_spoke || attempt > 0)) {
          plan_reply = reply;
          break;
        }
      }
      nlohmann::json round{{"event", "dialogue"}, {"step", view.step}, {"attempt", attempt},
                           {"calls", calls}, {"dialogue_calls", calls.size()}};
      if (plan_reply.empty()) {
        last_reason = fmt::format("no EXECUTE block after {} calls", max_calls_);
        feedback = "The dialogue ended without an EXECUTE block.";
        round["outcome"] = last_reason;
        context.trace.push_back(round);
        continue;
      }
      auto actions = roco::parse_execute_block(plan_reply, context.env, robots);
      std::vector<std::string> reasons;
      if (!actions) {
        std::istringstream problems(actions.error().message);
        for (std::string line; std::getline(problems, line);) reasons.push_back(line);
      } else {
        reasons = roco::check_feasibility(context.env, view.state, *actions);
      }
      if (reasons.empty()) {
        round["outcome"] = "execute";
        context.trace.push_back(round);
        std::map<std::string, Skill> skills;
        for (const auto& [robot, skill] : *actions) {
          if (!skill.is_idle()) skills[robot] = skill;
        }
        last_plan_ = skills;
        return StepProposal::act(std::move(skills));
      }
      last_reason = join(reasons, "; ");
      round["outcome"] = "feedback";
      round["reasons"] = reasons;
      context.trace.push_back(round);
      std::string block = plan_reply.substr(plan_reply.rfind("EXECUTE"));
      feedback = "Plans below failed to execute, improve them:\n" + block + "\nReasons:\n";
      for (const auto& r : reasons) feedback += "- " + r + "\n";
    }
    return StepProposal::failed("planner", fmt::format("no feasible plan after {} re-plans: {}",
                                                       max_replans_, last_reason));
  }

  void observe(PlannerContext&, const std::vector<TimelineEntry>& outcomes) override {
    std::vector<std::string> parts;
    for (const auto& o : outcomes) {
      if (o.skill == "stay()") continue;
      parts.push_back(o.robot + " " + o.skill + (o.succeeded ? " succeeded" : " failed: " + o.reason));
    }
    ++rounds_;
    history_ += fmt::format("Round {}: {}.\n", rounds_, parts.empty() ? "every robot stayed" : join(parts, "; "));
  }

 private:
  std::string system_prompt(const PlannerContext& context, const PlannerView& view, const std::string& agent,
                            const std::vector<std::string>& robots) const {
    return "### RoCo dialogue\n"
           "You are " + agent + ", one of the robots " + join(robots, ", ") +
           " that plan together by talking. You speak in the order " + join(robots, ", ") + ".\n"
           "[Rules]\n"
           "- In each round every robot does at most one skill: pick_and_place(<object>, <target>), "
           "transport(<object>, <area>) or stay().\n"
           "- Say who you are and what you can do, then propose the actions of this round.\n"
           "- When the plan of the round is agreed, write EXECUTE and then exactly one line per robot: "
           "NAME <robot> ACTION <skill>.\n"
           "- When the instruction has been accomplished, reply with a line DONE and no EXECUTE block.\n"
           "[Your view]\n"
           "Environment:\n" + private_view(view.observation, agent) +
           "[Task]\nInstruction: " + context.instruction + "\n";
  }

  std::string user_prompt(const PlannerContext&, const std::string& feedback,
                          const std::vector<std::pair<std::string, std::string>>& dialogue,
                          const std::string& agent, bool must_execute) const {
    std::string text = "[History]\n" + (history_.empty() ? "No round has been executed yet.\n" : history_);
    if (!feedback.empty()) text += "[Environment Feedback]\n" + feedback;
    text += "[Dialogue]\n";
    for (const auto& [speaker, reply] : dialogue) text += speaker + ": " + reply + "\n";
    text += "[Your turn]\nReply as " + agent + ".";
    if (must_execute) text += " You are the last to speak in this round: you must output EXECUTE and the plan.";
    return text + "\n";
  }

  int max_calls_;
  int max_replans_;
  int max_tokens_;
  double temperature_;
  std::string history_;
  int rounds_ = 0;
  std::map<std::string, Skill> last_plan_;
};

}  // namespace

void register_roco_planner(PlannerRegistry& registry) {
  registry.add({"roco",
                "RoCo-style dialogue: one LLM agent per robot, EXECUTE blocks, feedback re-plans",
                {{"max_calls", "10", "LLM calls per round before the last one must output EXECUTE"},
                 {"max_replans", "5", "re-plans per round after infeasible plans"},
                 {"max_tokens", "512", "tokens per dialogue call"},
                 {"temperature", "0", "sampling temperature of the dialogue calls"}}},
               [](const PlannerParams& params) { return std::make_unique<RocoPlanner>(params); });
}

}  // namespace lipbench
