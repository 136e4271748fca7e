#include "planners/roco/roco_planner.h"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include "planners/roco/prompts.h"
#include "planners/roco/roco_parser.h"
#include "planners/smart_llm/prompts.h"
#include "util/strings.h"

namespace lipbench {

namespace {

bool names(const std::string& list, const std::string& robot) {
  return std::regex_search(list, std::regex("\\b" + robot + "\\b"));
}

}  // namespace

std::string private_view(const std::string& observation, const std::string& robot) {
  static const std::regex access(R"(Reachable by ([^;]+); graspable by ([^.]+)\.)");
  static const std::regex area_line(R"(^- (.+) \(in the .+\)\. Spots: (.*)\.$)");
  static const std::regex object_line(R"(^- ([^:]+): (on|in) (.+?)\. (.*)$)");
  static const std::regex arm_grasp(R"(^(- \S+: robot arm at .*\.) It can grasp .*$)");
  std::vector<std::string> lines;
  {
    std::istringstream in(observation);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  // Handover spots as "area, spot", the supports of other objects, and this robot's kind.
  std::set<std::string> handovers, supports;
  bool mobile = false;
  for (const auto& line : lines) {
    std::smatch m;
    if (std::regex_match(line, m, area_line)) {
      std::stringstream spots(m[2].str());
      for (std::string spot; std::getline(spots, spot, ',');) {
        spot.erase(0, spot.find_first_not_of(' '));
        const std::string marker = " (handover)";
        if (spot.size() > marker.size() && spot.ends_with(marker)) {
          handovers.insert(m[1].str() + ", " + spot.substr(0, spot.size() - marker.size()));
        }
      }
    } else if (std::regex_match(line, m, object_line)) {
      supports.insert(m[3]);
    }
    if (line.rfind("- " + robot + ": mobile robot", 0) == 0) mobile = true;
  }
  enum class Section { other, robots, objects } section = Section::other;
  std::string out;
  for (std::string line : lines) {
    if (line == "Robots:")
      section = Section::robots;
    else if (line == "Objects:")
      section = Section::objects;
    else if (line.rfind("- ", 0) != 0)
      section = Section::other;
    std::smatch m;
    if (section == Section::robots && line.rfind("- " + robot + ":", 0) != 0 &&
        std::regex_match(line, m, arm_grasp)) {
      // Another arm's colour constraint is private to it; it tells the others in the dialogue.
      line = m[1].str() + " It tells the others itself what it may grasp.";
    }
    if (section == Section::objects && std::regex_match(line, m, object_line)) {
      const std::string prefix = "- " + m[1].str() + ": " + m[2].str() + " " + m[3].str() + ". ";
      std::string mine;
      if (mobile) {
        if (m[3] == robot)
          mine = "It is on your tray.";
        else if (m[2] == "on" && handovers.count(m[3]) && !supports.count(m[1]))
          mine = "You can take it from its handover spot.";
        else if (m[2] == "on" && handovers.count(m[3]))
          mine = "It is on a handover spot, under another object.";
        else
          mine = "You cannot take it: it is not on a handover spot.";
      } else {
        std::smatch a;
        const std::string rest = m[4];
        if (std::regex_search(rest, a, access) && names(a[1], robot)) {
          mine = names(a[2], robot) ? "You can reach and grasp it."
                                    : "You can reach it but may not grasp it.";
        } else {
          mine = "You cannot reach it.";
        }
      }
      line = prefix + mine;
    }
    out += line + "\n";
  }
  return out;
}

namespace {

enum class NoPlan { move_on, fail };
enum class History { full, outcomes };

class RocoPlanner : public Planner {
 public:
  explicit RocoPlanner(const PlannerParams& params)
      : max_calls_(static_cast<int>(param_int(params, "max_calls"))),
        num_replans_(static_cast<int>(param_int(params, "num_replans"))),
        episode_length_(static_cast<int>(param_int(params, "episode_length"))),
        max_tokens_(static_cast<int>(param_int(params, "max_tokens"))),
        temperature_(param_double(params, "temperature")),
        continue_after_failure_(param_bool(params, "continue_after_failure")),
        ends_at_goal_(param_bool(params, "ends_at_goal")) {
    if (max_calls_ < 1) throw std::invalid_argument("roco: max_calls must be >= 1");
    if (num_replans_ < 1) throw std::invalid_argument("roco: num_replans must be >= 1");
    if (episode_length_ < 1) throw std::invalid_argument("roco: episode_length must be >= 1");
    if (max_tokens_ < 1) throw std::invalid_argument("roco: max_tokens must be >= 1");
    const std::string& no_plan = param_string(params, "on_no_plan");
    if (no_plan == "move_on")
      on_no_plan_ = NoPlan::move_on;
    else if (no_plan == "fail")
      on_no_plan_ = NoPlan::fail;
    else
      throw std::invalid_argument("roco: on_no_plan must be move_on or fail, not '" + no_plan +
                                  "'");
    const std::string& history = param_string(params, "history");
    if (history == "full")
      history_mode_ = History::full;
    else if (history == "outcomes")
      history_mode_ = History::outcomes;
    else
      throw std::invalid_argument("roco: history must be full or outcomes, not '" + history + "'");
  }

  bool continues_after_failed_skill() const override { return continue_after_failure_; }
  bool ends_at_goal() const override { return ends_at_goal_; }

  StepProposal propose(PlannerContext& context, const PlannerView& view) override {
    pending_.reset();
    if (view.step > episode_length_) {
      return StepProposal::failed(
          "step_limit", fmt::format("episode length of {} rounds reached", episode_length_));
    }
    const std::vector<std::string> robots = context.env.robot_names();
    std::vector<std::string> previous_chat;  // the earlier dialogues of this round
    std::vector<std::string> feedback;       // one entry per earlier dialogue of this round
    std::string last_reason = "no plan";
    for (int attempt = 0; attempt < num_replans_; ++attempt) {
      std::vector<std::string> current_chat;
      std::string plan_reply, final_agent;
      nlohmann::json calls = nlohmann::json::array();
      for (int call = 0; call < max_calls_; ++call) {
        const std::string& agent = robots[static_cast<std::size_t>(call) % robots.size()];
        llm::GenerateRequest request;
        const std::string system =
            system_prompt(context, view, agent, robots, previous_chat, feedback, current_chat);
        const std::string user = smart_llm::fill_prompt(
            call == max_calls_ - 1 ? roco::last_turn_template() : roco::turn_template(),
            {{"robot", agent}});
        request.messages = {{"system", system}, {"user", user}};
        request.prompt = system + "\n" + user;
        request.max_tokens = max_tokens_;
        request.temperature = temperature_;
        request.sample_index = attempt;
        auto answer = context.model.generate(request);
        if (!answer)
          return StepProposal::failed("llm", "LLM generation failed: " + answer.error().message);
        const std::string& reply = answer->texts.at(0);
        const std::string finish =
            answer->finish_reasons.empty() ? "" : answer->finish_reasons.front();
        calls.push_back({{"agent", agent},
                         {"prompt_chars", system.size() + user.size()},
                         {"tokens_in", answer->stats.tokens_in},
                         {"finish_reason", finish},
                         {"reply", reply}});
        current_chat.push_back("[" + agent + "]:\n" + trimmed(reply));
        if (roco::declares_done(reply)) {
          context.trace.push_back({{"event", "dialogue"},
                                   {"step", view.step},
                                   {"attempt", attempt},
                                   {"calls", calls},
                                   {"outcome", "done"}});
          return StepProposal::finished();
        }
        const bool everyone_spoke = call + 1 >= static_cast<int>(robots.size());
        final_agent = agent;
        plan_reply = reply;
        if (reply.find("EXECUTE") != std::string::npos && (everyone_spoke || attempt > 0)) break;
      }
      nlohmann::json round{{"event", "dialogue"},
                           {"step", view.step},
                           {"attempt", attempt},
                           {"calls", calls},
                           {"dialogue_calls", calls.size()}};
      previous_chat.insert(previous_chat.end(), current_chat.begin(), current_chat.end());
      auto actions = roco::parse_execute_block(plan_reply, context.env, robots);
      std::vector<std::string> reasons;
      if (!actions) {
        std::istringstream problems(actions.error().message);
        for (std::string line; std::getline(problems, line);) reasons.push_back(line);
        last_reason = join(reasons, "; ");
        round["outcome"] = "parse";
        round["reasons"] = reasons;
        context.trace.push_back(round);
        feedback.push_back("This previous response from [" + final_agent + "] failed to parse: '" +
                           trimmed(plan_reply) + "'\n" + join(reasons, "\n") +
                           "\nRe-format it to follow [Action Output Instruction] strictly.");
        continue;
      }
      reasons = roco::check_feasibility(context.env, view.state, *actions);
      if (std::all_of(actions->begin(), actions->end(),
                      [](const auto& a) { return a.second.is_idle(); })) {
        reasons.push_back(
            "You cannot all stay: the task is not complete, at least one robot must act.");
      }
      if (reasons.empty()) {
        round["outcome"] = "execute";
        context.trace.push_back(round);
        std::map<std::string, Skill> skills;
        for (const auto& [robot, skill] : *actions) {
          if (!skill.is_idle()) skills[robot] = skill;
        }
        pending_ = Pending{plan_text(*actions, robots), previous_chat};
        return StepProposal::act(std::move(skills));
      }
      last_reason = join(reasons, "; ");
      round["outcome"] = "feedback";
      round["reasons"] = reasons;
      context.trace.push_back(round);
      feedback.push_back("The plan below is not feasible:\n" + plan_text(*actions, robots) +
                         "\nReasons:\n" + join(reasons, "\n"));
    }
    if (on_no_plan_ == NoPlan::fail) {
      return StepProposal::failed("planner", fmt::format("no feasible plan after {} dialogues: {}",
                                                         num_replans_, last_reason));
    }
    // The original (run_dialog.py) moves on to the next round without executing anything.
    context.trace.push_back({{"event", "no_plan"}, {"step", view.step}, {"reason", last_reason}});
    return StepProposal::act({});
  }

  void observe(PlannerContext&, const std::vector<TimelineEntry>& outcomes) override {
    if (!pending_) return;
    std::vector<std::string> parts;
    bool failed = false;
    for (const auto& o : outcomes) {
      failed = failed || !o.succeeded;
      if (o.skill == "stay()") continue;
      parts.push_back(o.robot + " " + o.skill +
                      (o.succeeded ? " succeeded" : " failed: " + o.reason));
    }
    const std::string outcome = parts.empty() ? "every robot stayed" : join(parts, "; ");
    if (failed) {
      failed_plans_.push_back(pending_->plan);
    } else {
      failed_plans_.clear();
      if (history_mode_ == History::full) {
        rounds_.push_back("[Chat History]\n" + join(pending_->chat, "\n") +
                          "\n[Executed Action]\n" + pending_->plan);
      } else {
        rounds_.push_back(outcome);
      }
    }
    pending_.reset();
  }

 private:
  /// The plan of a round as the original records it: "NAME <robot> ACTION <skill>" lines.
  static std::string plan_text(const std::map<std::string, Skill>& actions,
                               const std::vector<std::string>& robots) {
    std::string text;
    for (const auto& robot : robots) {
      auto it = actions.find(robot);
      if (!text.empty()) text += '\n';
      text += "NAME " + robot + " ACTION ";
      text += it == actions.end() ? "stay()" : to_string(it->second);
    }
    return text;
  }

  static std::string trimmed(const std::string& text) {
    const auto b = text.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return "";
    return text.substr(b, text.find_last_not_of(" \t\r\n") - b + 1);
  }

  std::string system_prompt(const PlannerContext& context, const PlannerView& view,
                            const std::string& agent, const std::vector<std::string>& robots,
                            const std::vector<std::string>& previous_chat,
                            const std::vector<std::string>& feedback,
                            const std::vector<std::string>& current_chat) const {
    std::string history;
    if (!rounds_.empty()) {
      history = "[History]\n";
      for (std::size_t i = 0; i < rounds_.size(); ++i)
        history += fmt::format("== Round#{} ==\n{}\n", i, rounds_[i]);
      history += "== Current Round ==\n";
    }
    std::string failed;
    if (!failed_plans_.empty()) {
      failed = "Plans below failed to execute, improve them:\n" + join(failed_plans_, "\n") + "\n";
    }
    std::vector<std::string> others;
    for (const auto& r : robots) {
      if (r != agent) others.push_back(r);
    }
    return smart_llm::fill_prompt(
        roco::system_template(),
        {{"history", history},
         {"failed_plans", failed},
         {"robot", agent},
         {"others", others.empty() ? "nobody" : join(others, ", ")},
         {"order", join(robots, ", ")},
         {"instruction", context.instruction},
         {"view", private_view(view.observation, agent)},
         {"previous_chat",
          previous_chat.empty() ? "" : "[Previous Chat]\n" + join(previous_chat, "\n") + "\n"},
         {"feedback",
          feedback.empty() ? "" : "[Environment Feedback]\n" + join(feedback, "\n") + "\n"},
         {"current_chat",
          current_chat.empty() ? "" : "[Current Chat]\n" + join(current_chat, "\n") + "\n"}});
  }

  /// The plan proposed in the current round and the dialogue that led to it, until observed.
  struct Pending {
    std::string plan;
    std::vector<std::string> chat;
  };

  int max_calls_;
  int num_replans_;
  int episode_length_;
  int max_tokens_;
  double temperature_;
  bool continue_after_failure_;
  bool ends_at_goal_;
  NoPlan on_no_plan_ = NoPlan::move_on;
  History history_mode_ = History::full;
  std::vector<std::string> rounds_;        ///< [History]: one entry per executed round
  std::vector<std::string> failed_plans_;  ///< plans that failed to execute since the last success
  std::optional<Pending> pending_;
};

}  // namespace

void register_roco_planner(PlannerRegistry& registry) {
  registry.add(
      {"roco",
       "RoCo-style dialogue: one LLM agent per robot, EXECUTE blocks, feedback re-plans",
       {{"max_calls", "10", "LLM calls per dialogue before the last one must output EXECUTE"},
        {"num_replans", "5", "dialogues per round (the first and its re-plans after feedback)"},
        {"episode_length", "10", "rounds after which the episode ends (the original's -t)"},
        {"on_no_plan", "move_on",
         "when no dialogue of a round gives a feasible plan: move_on (the round passes) or fail"},
        {"continue_after_failure", "true",
         "a failed skill comes back as a failed plan in the next round instead of ending the "
         "trial"},
        {"ends_at_goal", "true",
         "the episode ends when the goal holds, as the original's environment"},
        {"history", "full",
         "[History]: full (each round's chat and action) or outcomes (one line per round)"},
        {"max_tokens", "512", "tokens per dialogue call"},
        {"temperature", "0", "sampling temperature of the dialogue calls"}},
       "RoCo"},
      [](const PlannerParams& params) { return std::make_unique<RocoPlanner>(params); });
}

}  // namespace lipbench
